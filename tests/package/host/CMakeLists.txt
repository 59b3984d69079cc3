# A host of the installed lpv package (tests/package): find_package, link lpv::gi, run the GI's
# shaders and CPU maths. Builds on its own:
#   cmake -S tests/package/host -B <dir> -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(lpv_host_check LANGUAGES CXX)

find_package(lpv 0.1 CONFIG REQUIRED)

# What the package must not push onto a host: app-only libraries, GLM options, GLSL folders.
# Fails when `property` of `target` matches `pattern`, saying what that does to a host.
function(refuse target property pattern what)
    get_target_property(value ${target} ${property})
    if(value MATCHES "${pattern}")
        message(FATAL_ERROR "${target} ${what}: ${value}")
    endif()
endfunction()
foreach(target lpv::engine lpv::direct lpv::gi_core lpv::gi)
    if(NOT TARGET ${target})
        message(FATAL_ERROR "the lpv package has no target ${target}")
    endif()
    refuse(${target} INTERFACE_LINK_LIBRARIES "glfw|TinyGLTF|OpenEXR|nlohmann"
           "brings app-only libraries to its host")
    refuse(${target} INTERFACE_COMPILE_DEFINITIONS "GLM_" "forces GLM options on its host")
    refuse(${target} INTERFACE_INCLUDE_DIRECTORIES "shaders"
           "puts a shader folder on its host's include path")
endforeach()

set(CMAKE_CXX_STANDARD 20)
add_executable(lpv_host_check main.cpp)
target_link_libraries(lpv_host_check PRIVATE lpv::gi lpv::direct)
# The CPU maths alone: links without the engine or Vulkan.
add_executable(lpv_core_check core_check.cpp)
target_link_libraries(lpv_core_check PRIVATE lpv::gi_core)

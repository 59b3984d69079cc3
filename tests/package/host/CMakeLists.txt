# A host of the installed lpv package (tests/package): find_package, link lpv::gi, run the GI's
# shaders and CPU maths. Builds on its own:
#   cmake -S tests/package/host -B <dir> -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(lpv_host_check LANGUAGES CXX)

find_package(lpv 0.1 CONFIG REQUIRED)

# What the package must not push onto a host: app-only libraries, GLM options, GLSL folders.
foreach(target lpv::engine lpv::direct lpv::gi_core lpv::gi)
    if(NOT TARGET ${target})
        message(FATAL_ERROR "the lpv package has no target ${target}")
    endif()
    get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
    if(links MATCHES "glfw|TinyGLTF|OpenEXR|nlohmann")
        message(FATAL_ERROR "${target} brings app-only libraries to its host: ${links}")
    endif()
    get_target_property(definitions ${target} INTERFACE_COMPILE_DEFINITIONS)
    if(definitions MATCHES "GLM_")
        message(FATAL_ERROR "${target} forces GLM options on its host: ${definitions}")
    endif()
    get_target_property(includes ${target} INTERFACE_INCLUDE_DIRECTORIES)
    if(includes MATCHES "shaders")
        message(FATAL_ERROR "${target} puts a shader folder on its host's include path: ${includes}")
    endif()
endforeach()

set(CMAKE_CXX_STANDARD 20)
add_executable(lpv_host_check main.cpp)
target_link_libraries(lpv_host_check PRIVATE lpv::gi lpv::direct)
# The CPU maths alone: links without the engine or Vulkan.
add_executable(lpv_core_check core_check.cpp)
target_link_libraries(lpv_core_check PRIVATE lpv::gi_core)

# A host engine's program that takes the GI from the installed lpv package. Builds on its own:
#   cmake -S samples/host -B <dir> -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build <dir>
#   <dir>/lpv_host [out.pfm]
# tests/package installs the project into a scratch prefix and builds and runs this from another
# folder (Package.TheHostSampleBuildsAgainstTheInstalledPackageAndLightsItsRoom).
cmake_minimum_required(VERSION 3.25)
project(lpv_host_sample LANGUAGES CXX)

find_package(lpv 0.1 CONFIG REQUIRED)
# The host's own shaders, compiled as a host would (glslang), into C arrays.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
foreach(stage vert frag)
    set(header ${CMAKE_CURRENT_BINARY_DIR}/gbuffer_${stage}.h)
    add_custom_command(
        OUTPUT ${header}
        COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 --vn gbuffer_${stage}
                -o ${header} ${CMAKE_CURRENT_SOURCE_DIR}/gbuffer.${stage}
        DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gbuffer.${stage}
        COMMENT "host shader gbuffer.${stage}")
    list(APPEND headers ${header})
endforeach()

add_executable(lpv_host main.cpp ${headers})
set_target_properties(lpv_host PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
target_include_directories(lpv_host PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(lpv_host PRIVATE lpv::gi)

cmake_minimum_required(VERSION 3.25)
project(lpv_engine VERSION 0.1.0 LANGUAGES C CXX)

# Light Propagation Volumes engine module: an engine core (Vulkan context, render graph, module
# registry) under engine/, feature modules under modules/, GLSL under shaders/, programs under
# samples/, tests under tests/. See README.md.

option(ENGINE_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(ENGINE_BUILD_TESTS "Build the test suite" ON)
option(ENGINE_BUILD_SAMPLES "Build the sample programs" ON)
option(ENGINE_FUZZ "Build the libFuzzer target gltf_fuzzer (clang; the sanitize preset)" OFF)
option(ENGINE_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer (the sanitize preset)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

if(ENGINE_SANITIZE)
    # Any UB report fails (no recovery); frame pointers for the leak checker's stacks. How the
    # tests run under it (suppressions, preloads): README, Tests.
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EngineWarnings)
include(EngineShaders)

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(stb REQUIRED IMPORTED_TARGET stb)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Every compiled shader lands here; the runtime finds SPIR-V by name under this folder.
set(ENGINE_SHADER_OUTPUT_DIR ${CMAKE_BINARY_DIR}/shaders CACHE INTERNAL "")

add_subdirectory(engine)
add_subdirectory(modules)
add_subdirectory(shaders)
if(ENGINE_BUILD_SAMPLES)
    add_subdirectory(samples)
endif()
if(ENGINE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()

cmake_minimum_required(VERSION 3.25)
project(lpv_engine VERSION 0.1.0 LANGUAGES C CXX)

# Light Propagation Volumes engine module: an engine core (Vulkan context, render graph, module
# registry) under engine/, feature modules under modules/, GLSL under shaders/, programs under
# samples/, tests under tests/. See README.md.

option(ENGINE_WERROR "Treat compiler warnings as errors (CI)" OFF)
# Tests and samples by default only where this is the top-level project: a host that adds it with
# add_subdirectory or FetchContent gets the libraries alone.
option(ENGINE_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(ENGINE_BUILD_SAMPLES "Build the sample programs" ${PROJECT_IS_TOP_LEVEL})
option(ENGINE_INSTALL "Install rules and the lpv CMake package" ${PROJECT_IS_TOP_LEVEL})
option(ENGINE_FUZZ "Build the libFuzzer target gltf_fuzzer (clang; the sanitize preset)" OFF)
option(ENGINE_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer (the sanitize preset)" OFF)

# The libraries are STATIC unless BUILD_SHARED_LIBS is ON, and position-independent either way,
# so that a host can link them into its own shared library.
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# A build type and compile_commands.json are the top-level project's to choose.
if(PROJECT_IS_TOP_LEVEL)
    set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
    if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
        set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
    endif()
endif()

include(GNUInstallDirs)
# Installed headers go one level down (include/lpv/engine/..., include/lpv/lpv/...), so that a
# host's include path gains include/lpv and not our top-level folder names.
set(LPV_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/lpv)

if(ENGINE_SANITIZE)
    # Any UB report fails (no recovery); frame pointers for the leak checker's stacks. How the
    # tests run under it (suppressions, preloads): README, Tests.
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EngineWarnings)
include(EngineLibrary)
include(EngineShaders)

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(Threads REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(stb REQUIRED IMPORTED_TARGET stb)
# Dear ImGui: the sample app's settings window only (samples/common, samples/scenes).
pkg_check_modules(imgui REQUIRED IMPORTED_TARGET imgui)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Every compiled shader lands here (.spv, and .spv.h to embed): cmake/EngineShaders.cmake. Each
# library that owns shaders compiles and embeds them; shaders/ holds the GLSL.
set(ENGINE_SHADER_OUTPUT_DIR ${PROJECT_BINARY_DIR}/shaders CACHE INTERNAL "")

add_subdirectory(engine)
add_subdirectory(modules)
if(ENGINE_INSTALL)
    include(cmake/EngineInstall.cmake)
endif()
if(ENGINE_BUILD_SAMPLES)
    add_subdirectory(samples)
endif()
if(ENGINE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
include(EngineDocs)

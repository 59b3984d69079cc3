# gltf_fuzzer: libFuzzer on the glTF loader (ENGINE_FUZZ, clang only; the sanitize preset turns
# it on). The loader's three sources are compiled into the target itself with libFuzzer's
# coverage instrumentation, so that the rest of the engine needs no second build.
# Run it with tests/fuzz/run.sh (what CI does); crashes it finds go into regressions/.
if(NOT ENGINE_FUZZ)
    return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ENGINE_FUZZ needs clang (libFuzzer): use the sanitize preset, which "
                        "sets CMAKE_CXX_COMPILER=clang++")
endif()
set(loader ${PROJECT_SOURCE_DIR}/engine/src/scene)
add_executable(gltf_fuzzer gltf_fuzzer.cpp
    ${loader}/gltf.cpp ${loader}/gltf_json.cpp ${loader}/scene.cpp)
target_include_directories(gltf_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/engine/include ${loader})
target_compile_options(gltf_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(gltf_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(gltf_fuzzer PRIVATE glm::glm fmt::fmt PkgConfig::stb TinyGLTF::TinyGLTF
                                          nlohmann_json::nlohmann_json)

# They set up the fixture gltf_files: the files they write are validated by tests/validator.
engine_add_test(scene_tests LABELS unit PROPERTIES FIXTURES_SETUP gltf_files SOURCES
    gltf_shared_test.cpp
    gltf_broken_test.cpp
    gltf_valid_test.cpp
    gltf_hostile_test.cpp
    builtin_test.cpp)
target_compile_definitions(scene_tests PRIVATE
    FUZZ_REGRESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/regressions")

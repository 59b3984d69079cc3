# The Khronos glTF-Validator as a second opinion on the scene tests' files (README.md here). It
# runs after the scene tests, which write the files: they set up the ctest fixture gltf_files.
engine_add_test(gltf_validator_tests LABELS unit SOURCES validator_test.cpp
    PROPERTIES FIXTURES_REQUIRED gltf_files)
target_compile_definitions(gltf_validator_tests PRIVATE
    VALIDATOR_DIR="${CMAKE_CURRENT_SOURCE_DIR}" PROJECT_DIR="${PROJECT_SOURCE_DIR}")

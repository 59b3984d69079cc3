engine_add_test(app_tests LABELS "gpu;app" RESOURCE_LOCK xvfb SOURCES app_test.cpp)
target_compile_definitions(app_tests PRIVATE LPV_SCENES_EXE="$<TARGET_FILE:lpv_scenes>"
    LPV_SCORE_EXE="$<TARGET_FILE:lpv_score>" LPV_TRUTH_KIT_DIR="${PROJECT_SOURCE_DIR}/tests/truth")
add_dependencies(app_tests lpv_scenes lpv_score)

engine_add_test(app_tests LABELS "gpu;app" RESOURCE_LOCK xvfb SOURCES app_test.cpp)
target_compile_definitions(app_tests PRIVATE LPV_SCENES_EXE="$<TARGET_FILE:lpv_scenes>"
    LPV_SCORE_EXE="$<TARGET_FILE:lpv_score>")
add_dependencies(app_tests lpv_scenes lpv_score)

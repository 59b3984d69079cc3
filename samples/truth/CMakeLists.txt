# The truth kit's scorer: a library the tests use (load a kit scene, score an image of indirect
# light against its Cycles truth, side-by-side images) and lpv_score, which renders the kit with
# the engine and prints the scores.
add_library(lpv_truth STATIC src/kit.cpp src/score.cpp)
target_include_directories(lpv_truth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lpv_truth PUBLIC lpv::engine lpv::assets PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(lpv_truth PRIVATE
    LPV_TRUTH_KIT_DIR="${PROJECT_SOURCE_DIR}/tests/truth")
engine_set_warnings(lpv_truth)

add_executable(lpv_score score_main.cpp)
target_link_libraries(lpv_score PRIVATE lpv_truth sample_common nlohmann_json::nlohmann_json)
engine_set_warnings(lpv_score)

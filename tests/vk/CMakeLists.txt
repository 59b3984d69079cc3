engine_add_test(vk_tests LABELS gpu SOURCES
    context_test.cpp
    compute_test.cpp
    graphics_test.cpp
    layered_test.cpp
    timestamps_test.cpp
    allocator_test.cpp
    persistent_test.cpp)
# The build's SPIR-V files (EngineShaders.cmake), for tests that spoil a copy of one.
target_compile_definitions(vk_tests PRIVATE ENGINE_BUILT_SHADERS="${ENGINE_SHADER_OUTPUT_DIR}")

# Windowed mode needs a display: ctest runs it under a virtual X server.
find_program(XVFB_RUN xvfb-run)
add_executable(window_tests window_test.cpp)
target_link_libraries(window_tests PRIVATE test_support GTest::gtest_main)
engine_set_warnings(window_tests)
if(XVFB_RUN)
    add_test(NAME Window.PresentsFramesAndSurvivesAResize
             COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" $<TARGET_FILE:window_tests>)
    set_tests_properties(Window.PresentsFramesAndSurvivesAResize PROPERTIES
        LABELS "gpu;window" ENVIRONMENT "XDG_RUNTIME_DIR=/tmp" TIMEOUT 120
        RESOURCE_LOCK xvfb)
else()
    message(WARNING "xvfb-run not found: the windowed-mode test is not registered (bash .ci/setup installs xvfb)")
endif()

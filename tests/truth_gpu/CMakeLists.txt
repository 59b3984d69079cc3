# The GI against the truth kit (tests/truth): one test per goal of the image-quality issue, on
# lavapipe, with the engine's default settings.
engine_add_test(truth_tests LABELS "gpu;truth" SOURCES truth_test.cpp
    LIBS lpv_truth sample_common)

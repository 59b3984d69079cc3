# Image comparison, the truth kit's scores and the half-float conversions (no GPU).
engine_add_test(image_tests LABELS unit SOURCES image_compare_test.cpp half_test.cpp
    LIBS lpv_truth Imath::Imath)

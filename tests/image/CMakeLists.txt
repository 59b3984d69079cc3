# Image comparison and the truth kit's scores (no GPU).
engine_add_test(image_tests LABELS unit SOURCES image_compare_test.cpp LIBS lpv_truth)

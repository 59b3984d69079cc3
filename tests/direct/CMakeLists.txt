engine_add_test(direct_unit_tests LABELS unit SOURCES cascades_test.cpp reference_image_test.cpp reference_tracer.cpp
                LIBS lpv::direct)
target_compile_definitions(direct_unit_tests PRIVATE TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
engine_add_test(direct_gpu_tests LABELS gpu SOURCES direct_render_test.cpp reference_tracer.cpp
                LIBS sample_common)
target_compile_definitions(direct_gpu_tests PRIVATE TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")

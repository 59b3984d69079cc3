engine_add_test(bench_tests LABELS "gpu;bench" SOURCES bench_smoke_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(bench_tests PRIVATE LPV_BENCH_EXE="$<TARGET_FILE:lpv_bench>")
add_dependencies(bench_tests lpv_bench)
# samples/benchmark/ab.sh: bad arguments are refused with the reason, before anything is built.
add_test(NAME ab_script_refuses_a_missing_shader_folder
         COMMAND bash ${PROJECT_SOURCE_DIR}/samples/benchmark/ab.sh --shaders
                 ${CMAKE_CURRENT_BINARY_DIR}/no-such-folder)
set_tests_properties(ab_script_refuses_a_missing_shader_folder PROPERTIES LABELS "unit;bench"
                     PASS_REGULAR_EXPRESSION "--shaders needs a folder of SPIR-V files")
add_test(NAME ab_script_refuses_an_unknown_base
         COMMAND bash ${PROJECT_SOURCE_DIR}/samples/benchmark/ab.sh no-such-ref-0d1f --rounds 1
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ab_script_refuses_an_unknown_base PROPERTIES LABELS "unit;bench"
                     PASS_REGULAR_EXPRESSION "'no-such-ref-0d1f' is not a commit of this repository")
# lpv_bench's table rows take the engine's limits, refused by name before any device opens.
# Labelled "bench" only, not "unit": the sanitizer build (-L unit) does not build lpv_bench.
add_test(NAME bench_refuses_a_grid_the_engine_does_not_take
         COMMAND lpv_bench --lpv-sizes 8,3 --out ${CMAKE_CURRENT_BINARY_DIR}/refused)
set_tests_properties(bench_refuses_a_grid_the_engine_does_not_take PROPERTIES LABELS "bench"
                     PASS_REGULAR_EXPRESSION "--lpv-sizes = 3 is out of range \\[4, 128\\]")
add_test(NAME bench_refuses_an_empty_table_row
         COMMAND lpv_bench --rsm-sizes 32,,64 --out ${CMAKE_CURRENT_BINARY_DIR}/refused)
set_tests_properties(bench_refuses_an_empty_table_row PROPERTIES LABELS "bench"
                     PASS_REGULAR_EXPRESSION "--rsm-sizes '32,,64': an empty item")
add_test(NAME bench_refuses_an_output_folder_it_cannot_make
         COMMAND lpv_bench --quick --out /proc/lpv_bench_out)
set_tests_properties(bench_refuses_an_output_folder_it_cannot_make PROPERTIES LABELS "bench"
                     PASS_REGULAR_EXPRESSION "--out /proc/lpv_bench_out: cannot create the folder")

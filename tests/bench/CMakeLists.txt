engine_add_test(bench_tests LABELS "gpu;bench" SOURCES bench_smoke_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(bench_tests PRIVATE LPV_BENCH_EXE="$<TARGET_FILE:lpv_bench>")
add_dependencies(bench_tests lpv_bench)

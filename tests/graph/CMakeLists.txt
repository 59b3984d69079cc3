engine_add_test(graph_tests LABELS unit SOURCES
    graph_build_test.cpp
    graph_barrier_test.cpp
    graph_misuse_test.cpp
    graph_dump_test.cpp
    registry_test.cpp)

engine_add_test(vk_tests LABELS gpu SOURCES
    context_test.cpp
    compute_test.cpp
    graphics_test.cpp
    layered_test.cpp
    timestamps_test.cpp
    allocator_test.cpp)

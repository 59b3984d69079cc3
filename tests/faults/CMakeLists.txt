# Device faults (engine/include/engine/vk/faults.hpp): a lost device and exhausted memory during
# a frame, injected, end in a clear error, a clean teardown and (for memory) a working next frame.
engine_add_test(fault_tests LABELS gpu SOURCES device_fault_test.cpp LIBS sample_common)

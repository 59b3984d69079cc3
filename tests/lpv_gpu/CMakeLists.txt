engine_add_test(lpv_gpu_tests LABELS gpu SOURCES
    lpv_gpu_util.cpp
    propagation_gpu_test.cpp
    injection_gpu_test.cpp
    gi_test.cpp
    host_contract_test.cpp
    sky_test.cpp
    glossy_test.cpp
    translucency_test.cpp
    emission_test.cpp
    bounce_test.cpp
    LIBS lpv::gi lpv::direct sample_common)

# LPV maths and CPU reference (no GPU): SH constants, face table, injection, propagation, occlusion,
# the emitter mask and the resolve, and the transport against a form factor; the cascades' placement
# and the emitters' sampling (lpv::gi).
engine_add_test(lpv_math_tests LABELS unit SOURCES
    sh_basis_test.cpp
    face_table_test.cpp
    injection_test.cpp
    propagation_test.cpp
    occlusion_test.cpp
    mask_test.cpp
    transport_test.cpp
    LIBS lpv::gi_core)
engine_add_test(lpv_module_unit_tests LABELS unit SOURCES cascade_placement_test.cpp emitters_test.cpp
    LIBS lpv::gi)

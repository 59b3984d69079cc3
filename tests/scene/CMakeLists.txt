engine_add_test(scene_tests LABELS unit SOURCES
    gltf_shared_test.cpp
    gltf_broken_test.cpp
    gltf_valid_test.cpp
    gltf_hostile_test.cpp
    builtin_test.cpp)

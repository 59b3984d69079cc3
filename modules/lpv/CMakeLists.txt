# Light Propagation Volumes. lpv_core: the maths shared with the shaders (lpv/lpv_math.hpp wraps
# shaders/include/lpv/lpv_math.h, found through eng::engine's public include dirs), the grid
# conventions and the CPU reference of injection, propagation and resolve. No GPU code.
add_library(lpv_core STATIC src/cpu_reference.cpp)
add_library(lpv::core ALIAS lpv_core)
target_include_directories(lpv_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lpv_core PUBLIC eng::engine)
engine_set_warnings(lpv_core)

# module_lpv: the GPU module (render-graph nodes and variants), on top of lpv_core.
add_library(module_lpv STATIC
    src/cascades.cpp
    src/lpv_module.cpp
    src/node_inject_compute.cpp
    src/node_inject_graphics.cpp
    src/node_propagate_compute.cpp
    src/node_propagate_graphics.cpp
    src/node_resolve.cpp
    src/node_rsm.cpp
    src/node_voxelize.cpp)
add_library(eng::lpv ALIAS module_lpv)
target_include_directories(module_lpv PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(module_lpv PUBLIC lpv_core eng::direct)
engine_set_warnings(module_lpv)

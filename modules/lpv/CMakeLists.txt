# Light Propagation Volumes. lpv_core: the maths shared with the shaders (lpv/lpv_math.hpp wraps
# shaders/include/lpv/lpv_math.h, found through eng::engine's public include dirs), the grid
# conventions and the CPU reference of injection, propagation and resolve. No GPU code.
add_library(lpv_core STATIC src/cpu_reference.cpp)
add_library(lpv::core ALIAS lpv_core)
target_include_directories(lpv_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lpv_core PUBLIC eng::engine)
engine_set_warnings(lpv_core)

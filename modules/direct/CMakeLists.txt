# Direct lighting module: G-buffer, cascaded shadow maps, Blinn-Phong sun light, compose, tone map.
add_library(module_direct STATIC src/cascades.cpp src/direct_lighting.cpp)
add_library(eng::direct ALIAS module_direct)
target_include_directories(module_direct PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(module_direct PUBLIC eng::engine)
engine_set_warnings(module_direct)

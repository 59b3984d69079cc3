# lpv_direct (lpv::direct): the direct lighting module. G-buffer, cascaded shadow maps,
# Blinn-Phong sun light, compose, tone map. Its shaders (shaders/direct/) are embedded in it.
engine_add_library(lpv_direct EXPORT direct SOURCES src/cascades.cpp src/direct_lighting.cpp)
target_link_libraries(lpv_direct PUBLIC lpv_engine)
include(${PROJECT_SOURCE_DIR}/shaders/direct/shaders.cmake)
engine_embed_shaders(lpv_direct NAMESPACE direct)

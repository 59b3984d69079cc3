# Light Propagation Volumes.
#
# lpv_gi_core (lpv::gi_core): the maths shared with the shaders (lpv/lpv_math.hpp wraps
# shaders/include/lpv/lpv_math.h, which is installed beside it), the grid conventions and the
# CPU reference of injection, propagation and resolve. No GPU code, and no engine: it needs
# only lpv::util (GLM, {fmt}).
engine_add_library(lpv_gi_core EXPORT gi_core SOURCES src/cpu_reference.cpp)
target_include_directories(lpv_gi_core PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/glsl_shared>)
target_link_libraries(lpv_gi_core PUBLIC lpv_util)
# The one GLSL header that C++ includes, alone in a folder of the build tree, so that the rest
# of shaders/include stays off the include path of whoever links the module.
configure_file(${PROJECT_SOURCE_DIR}/shaders/include/lpv/lpv_math.h
               ${CMAKE_CURRENT_BINARY_DIR}/glsl_shared/lpv/lpv_math.h COPYONLY)

# lpv_gi (lpv::gi): the GPU module (render-graph nodes and variants), on top of lpv_gi_core.
# Its shaders (shaders/lpv/) are embedded in it.
engine_add_library(lpv_gi EXPORT gi SOURCES
    src/cascades.cpp
    src/emitters.cpp
    src/geometry_pass.cpp
    src/lpv_module.cpp
    src/node_inject_compute.cpp
    src/node_inject_graphics.cpp
    src/node_propagate_compute.cpp
    src/node_propagate_graphics.cpp
    src/tiles.cpp
    src/node_resolve.cpp
    src/node_rsm.cpp
    src/node_voxelize.cpp
    src/node_sky.cpp
    src/node_fog.cpp
    src/node_glossy.cpp
    src/node_bounce.cpp
    src/node_floor.cpp
    src/settings.cpp)
target_link_libraries(lpv_gi PUBLIC lpv_gi_core lpv_engine)
include(${PROJECT_SOURCE_DIR}/shaders/lpv/shaders.cmake)
engine_embed_shaders(lpv_gi NAMESPACE lpv)

# lpv_engine (lpv::engine): the engine core. Vulkan context, resources, render graph, module
# registry, scene data and its GPU upload, CPU images, swapchain. Needs Vulkan, GLM and {fmt}
# only, so that a host links it without the app's libraries.
set(core_sources
    src/graph/compiler.cpp src/graph/dump.cpp src/graph/execute.cpp src/graph/executor.cpp
    src/graph/node_context.cpp src/graph/null_backend.cpp src/graph/persistent.cpp
    src/graph/readback.cpp src/graph/render_graph.cpp src/graph/usage.cpp
    src/frame/gbuffer.cpp src/frame/geometry.cpp
    src/image/image.cpp
    src/module/registry.cpp
    src/platform/swapchain.cpp
    src/scene/builtin.cpp src/scene/camera.cpp src/scene/gpu_scene.cpp src/scene/scene.cpp
    src/vk/allocator.cpp src/vk/check.cpp src/vk/context.cpp src/vk/faults.cpp
    src/vk/features.cpp src/vk/pipeline.cpp src/vk/resources.cpp src/vk/shaders.cpp
    src/vk/transfer.cpp)
# lpv_assets (lpv::assets): what programs add. glTF loading (tinygltf), image files (OpenEXR,
# stb), the GLFW window. Not part of the GI's dependencies.
set(asset_sources
    src/image/image_files.cpp
    src/platform/window.cpp
    src/scene/gltf.cpp src/scene/gltf_json.cpp)

# Every .cpp under src/ is in one of the two lists (a new file must be placed deliberately).
file(GLOB_RECURSE all_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} src/*.cpp)
list(REMOVE_ITEM all_sources ${core_sources} ${asset_sources})
if(all_sources)
    message(FATAL_ERROR "engine/CMakeLists.txt: ${all_sources} is in neither lpv_engine nor "
                        "lpv_assets; add it to core_sources or asset_sources")
endif()

# lpv_util (lpv::util): the header-only basics every library shares (eng::Error and fail(), GLM
# as the public headers use it), so that the CPU maths (lpv::gi_core) builds without the engine.
add_library(lpv_util INTERFACE)
add_library(lpv::util ALIAS lpv_util)
set_target_properties(lpv_util PROPERTIES EXPORT_NAME util)
target_include_directories(lpv_util INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${LPV_INSTALL_INCLUDEDIR}>)
target_compile_features(lpv_util INTERFACE cxx_std_20)
target_link_libraries(lpv_util INTERFACE glm::glm fmt::fmt)

engine_add_library(lpv_engine EXPORT engine SOURCES ${core_sources})
target_link_libraries(lpv_engine PUBLIC lpv_util Vulkan::Vulkan PRIVATE Threads::Threads)

engine_add_library(lpv_assets EXPORT assets SOURCES ${asset_sources})
target_link_libraries(lpv_assets
    PUBLIC lpv_engine
    PRIVATE glfw OpenEXR::OpenEXR PkgConfig::stb TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)

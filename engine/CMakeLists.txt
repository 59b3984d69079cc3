# The engine core: Vulkan context, resources, render graph, module registry, platform.
add_library(engine STATIC
    src/graph/compiler.cpp
    src/graph/dump.cpp
    src/graph/execute.cpp
    src/graph/executor.cpp
    src/graph/node_context.cpp
    src/graph/null_backend.cpp
    src/graph/render_graph.cpp
    src/graph/usage.cpp
    src/image/image.cpp
    src/scene/scene.cpp
    src/module/registry.cpp
    src/vk/allocator.cpp
    src/vk/check.cpp
    src/vk/context.cpp
    src/vk/features.cpp
    src/vk/pipeline.cpp
    src/vk/resources.cpp
    src/vk/shaders.cpp
    src/vk/transfer.cpp
)
add_library(eng::engine ALIAS engine)
target_include_directories(engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         ${PROJECT_SOURCE_DIR}/shaders/include)
target_link_libraries(engine PUBLIC Vulkan::Vulkan glm::glm fmt::fmt
    PRIVATE glfw Threads::Threads OpenEXR::OpenEXR PkgConfig::stb)
target_compile_definitions(engine PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS)
set_source_files_properties(src/vk/shaders.cpp PROPERTIES
    COMPILE_DEFINITIONS "ENGINE_SHADER_DIR=\"${ENGINE_SHADER_OUTPUT_DIR}\"")
engine_set_warnings(engine)
add_dependencies(engine shaders)

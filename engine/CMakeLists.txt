# The engine core: Vulkan context, resources, render graph, module registry, scenes, images,
# platform (window and swapchain). Every .cpp under src/ belongs to it.
file(GLOB_RECURSE engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(engine STATIC ${engine_sources})
add_library(eng::engine ALIAS engine)
target_include_directories(engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         ${PROJECT_SOURCE_DIR}/shaders/include)
target_link_libraries(engine
    PUBLIC Vulkan::Vulkan glm::glm fmt::fmt
    PRIVATE glfw Threads::Threads OpenEXR::OpenEXR PkgConfig::stb TinyGLTF::TinyGLTF
            nlohmann_json::nlohmann_json)
target_compile_definitions(engine PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS)
set_source_files_properties(src/vk/shaders.cpp PROPERTIES
    COMPILE_DEFINITIONS "ENGINE_SHADER_DIR=\"${ENGINE_SHADER_OUTPUT_DIR}\"")
engine_set_warnings(engine)
add_dependencies(engine shaders)

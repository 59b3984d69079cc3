cmake_minimum_required(VERSION 3.25)
project(bad_shader NONE)
include(${ENGINE_CMAKE_DIR}/EngineShaders.cmake)
# Shaders here come from this folder, not the project's shaders/.
set(ENGINE_SHADER_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
set(ENGINE_SHADER_OUTPUT_DIR ${CMAKE_BINARY_DIR}/shaders)
engine_add_shader(broken.comp)
engine_shader_target(shaders)

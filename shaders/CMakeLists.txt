# Every GLSL shader of the project, compiled at build time into ${ENGINE_SHADER_OUTPUT_DIR}.
# Each area lists its shaders in a shaders.cmake beside them.
file(GLOB shader_lists ${CMAKE_CURRENT_SOURCE_DIR}/*/shaders.cmake)
list(SORT shader_lists)
foreach(list_file ${shader_lists})
    include(${list_file})
endforeach()
engine_shader_target(shaders)

# Build-time GLSL -> SPIR-V. Shaders live under shaders/ and compile into
# ${ENGINE_SHADER_OUTPUT_DIR} (the build folder, never the source tree), one .spv per variant.
#
#   engine_add_shader(<path under shaders/> [VARIANT <name>] [DEFINES A=1 B ...])
#
# The runtime name of shaders/lpv/propagate.comp is "lpv/propagate.comp"; with VARIANT gather it is
# "lpv/propagate.gather.comp" (file lpv/propagate.gather.comp.spv). #include resolves against
# shaders/include and the shader's own folder; glslangValidator's depfile tracks included headers.
# A compile error fails the build and glslangValidator prints "ERROR: <file>:<line>: ...".
#
#   engine_shader_target(<target>)  creates the target that builds every shader added so far.

find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

get_filename_component(ENGINE_SHADER_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/../shaders ABSOLUTE)
set(ENGINE_SHADER_SOURCE_DIR ${ENGINE_SHADER_SOURCE_DIR} CACHE INTERNAL "")

function(engine_add_shader source)
    cmake_parse_arguments(ARG "" "VARIANT" "DEFINES" ${ARGN})
    get_filename_component(src ${ENGINE_SHADER_SOURCE_DIR}/${source} ABSOLUTE)
    if(NOT EXISTS ${src})
        message(FATAL_ERROR "engine_add_shader: ${src} does not exist")
    endif()
    get_filename_component(dir ${source} DIRECTORY)
    get_filename_component(file ${source} NAME)
    string(REGEX MATCH "\\.[A-Za-z]+$" stage_ext ${file})
    string(REGEX REPLACE "\\.[A-Za-z]+$" "" stem ${file})
    if(ARG_VARIANT)
        set(out_name "${stem}.${ARG_VARIANT}${stage_ext}.spv")
    else()
        set(out_name "${file}.spv")
    endif()
    if(dir)
        set(out ${ENGINE_SHADER_OUTPUT_DIR}/${dir}/${out_name})
    else()
        set(out ${ENGINE_SHADER_OUTPUT_DIR}/${out_name})
    endif()
    set(defines "")
    foreach(d ${ARG_DEFINES})
        list(APPEND defines "-D${d}")
    endforeach()
    get_filename_component(src_dir ${src} DIRECTORY)
    get_filename_component(out_dir ${out} DIRECTORY)
    add_custom_command(
        OUTPUT ${out}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
        COMMAND ${GLSLANG_VALIDATOR} --quiet --target-env vulkan1.3
                -I${ENGINE_SHADER_SOURCE_DIR}/include -I${src_dir} ${defines}
                --depfile ${out}.d -o ${out} ${src}
        DEPENDS ${src}
        DEPFILE ${out}.d
        COMMENT "GLSL ${source} ${ARG_VARIANT}"
        VERBATIM)
    set_property(GLOBAL APPEND PROPERTY ENGINE_SHADER_OUTPUTS ${out})
endfunction()

function(engine_shader_target target)
    get_property(outputs GLOBAL PROPERTY ENGINE_SHADER_OUTPUTS)
    add_custom_target(${target} ALL DEPENDS ${outputs})
endfunction()

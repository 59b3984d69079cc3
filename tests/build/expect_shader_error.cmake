# cmake -P: configure and build ${SOURCE}; pass only if the build fails and reports
# "broken.comp:<line>" for the line with the error.
file(REMOVE_RECURSE ${BINARY})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BINARY} -G Ninja
                        -DENGINE_CMAKE_DIR=${ENGINE_CMAKE_DIR}
                RESULT_VARIABLE configure_result OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT configure_result EQUAL 0)
    message(FATAL_ERROR "configuring the shader project failed:\n${out}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BINARY}
                RESULT_VARIABLE build_result OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(build_result EQUAL 0)
    message(FATAL_ERROR "the build succeeded although shaders/broken.comp has an error")
endif()
if(NOT out MATCHES "broken\\.comp:7:")
    message(FATAL_ERROR "the build failed but did not name broken.comp line 7:\n${out}")
endif()
if(EXISTS ${BINARY}/shaders/broken.comp.spv)
    message(FATAL_ERROR "a SPIR-V file was left behind for the broken shader")
endif()
message(STATUS "shader error reported as expected")

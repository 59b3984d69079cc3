# cmake -P: configure ${HOST_SOURCE} (which add_subdirectory's ${LPV_SOURCE}) in ${WORK}; the
# host's CMakeLists.txt holds the checks and fails the configure when one does not hold.
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${HOST_SOURCE} -B ${WORK} -G Ninja
                        -DLPV_SOURCE=${LPV_SOURCE} -DCMAKE_CXX_COMPILER=${CXX}
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT result EQUAL 0 OR NOT out MATCHES "lpv as a subdirectory: ok")
    message(FATAL_ERROR "configuring a host that adds lpv as a subdirectory failed:\n${out}")
endif()
message(STATUS "lpv as a subdirectory: ok")

# The targets that the README's main job (.ci/main) builds exist in this build: ninja's query
# tool fails on an unknown target, as the main job's build would on a fresh machine (a dry run,
# ninja -n, does not: it stops after checking the build files).
file(READ ${SCRIPT} text)
string(REGEX MATCHALL "--target[^\n]*" lines "${text}")
if(NOT lines)
    message(FATAL_ERROR "${SCRIPT} builds no --target: update this test")
endif()
foreach(line ${lines})
    string(REGEX REPLACE "^--target +" "" names "${line}")
    string(REGEX REPLACE " +" ";" names "${names}")
    foreach(name ${names})
        execute_process(COMMAND ${NINJA} -C ${BINARY} -t query ${name}
                        RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
        if(NOT rc EQUAL 0)
            message(FATAL_ERROR "${SCRIPT} builds target '${name}', which this build does not "
                                "have:\n${out}${err}")
        endif()
        message(STATUS "${SCRIPT}: target ${name} exists")
    endforeach()
endforeach()

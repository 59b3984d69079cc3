# cmake -P: install ${BUILD} into ${WORK}/staging, move it to ${WORK}/prefix, build
# ${HOST_SOURCE} against ${WORK}/prefix in ${WORK}/host and run it: tests/package/host's two
# checks, or with -DSAMPLE=ON samples/host's lpv_host (which writes ${WORK}/indirect.pfm). Fails
# on the first step that fails, with that step's output.
function(step what)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
    if(NOT result EQUAL 0)
        message(FATAL_ERROR "${what} failed (${result}):\n${out}")
    endif()
    message(STATUS "${what}: ok")
    set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
step("install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/staging)
file(RENAME ${WORK}/staging ${WORK}/prefix)
# Nothing of the app's side may be installed.
file(GLOB_RECURSE app_side ${WORK}/prefix/*gltf* ${WORK}/prefix/*window* ${WORK}/prefix/*assets*)
if(app_side)
    message(FATAL_ERROR "the package installs app-side files: ${app_side}")
endif()
step("configure the host" ${CMAKE_COMMAND} -S ${HOST_SOURCE} -B ${WORK}/host -G Ninja
     -DCMAKE_PREFIX_PATH=${WORK}/prefix -DCMAKE_CXX_COMPILER=${CXX}
     -DCMAKE_CXX_FLAGS=${HOST_FLAGS} -DCMAKE_EXE_LINKER_FLAGS=${HOST_FLAGS})
step("build the host" ${CMAKE_COMMAND} --build ${WORK}/host)
# Run from elsewhere than either tree: the SPIR-V travels inside the libraries.
if(SAMPLE)
    step("run the host sample" ${WORK}/host/lpv_host ${WORK}/indirect.pfm)
    message(STATUS "${step_output}")
    if(NOT EXISTS ${WORK}/indirect.pfm)
        message(FATAL_ERROR "the host sample wrote no image")
    endif()
else()
    step("run the CPU maths alone" ${WORK}/host/lpv_core_check)
    message(STATUS "${step_output}")
    step("run the host" ${WORK}/host/lpv_host_check)
    message(STATUS "${step_output}")
endif()

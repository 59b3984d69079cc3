# A shader error must fail the build and name the file and line: build a tiny project that uses
# cmake/EngineShaders.cmake on a broken shader and check what the build says.
add_test(NAME Build.AShaderErrorFailsTheBuildWithFileAndLine
         COMMAND ${CMAKE_COMMAND}
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/bad_shader
                 -DBINARY=${CMAKE_CURRENT_BINARY_DIR}/bad_shader
                 -DENGINE_CMAKE_DIR=${PROJECT_SOURCE_DIR}/cmake
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_shader_error.cmake)
set_tests_properties(Build.AShaderErrorFailsTheBuildWithFileAndLine PROPERTIES LABELS unit)

# The main job's build targets exist (a removed target broke it once, unnoticed: CI runs the
# test command, not the main job).
add_test(NAME Build.TheMainJobsTargetsExist
         COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/.ci/main
                 -DBINARY=${CMAKE_BINARY_DIR} -DNINJA=${CMAKE_MAKE_PROGRAM}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_targets.cmake)
set_tests_properties(Build.TheMainJobsTargetsExist PROPERTIES LABELS unit)

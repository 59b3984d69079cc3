# The installed package as a host sees it: cmake --install this build into a scratch prefix,
# move the prefix (an installed package must not remember where it was made), then configure,
# build and run tests/package/host from another folder against it (run_package_test.cmake).
if(NOT ENGINE_INSTALL)
    return()
endif()
set(host_flags "")
if(ENGINE_SANITIZE)
    # The installed static libraries are instrumented: the host links the sanitizer runtimes.
    set(host_flags "-fsanitize=address,undefined")
endif()
add_test(NAME Package.AHostFindsTheInstalledPackageBuildsAgainstItAndRunsTheGi
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD=${PROJECT_BINARY_DIR}
                 -DHOST_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/host
                 -DWORK=${PROJECT_BINARY_DIR}/test-output/Package
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -DHOST_FLAGS=${host_flags}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties(Package.AHostFindsTheInstalledPackageBuildsAgainstItAndRunsTheGi PROPERTIES
                     LABELS gpu ENVIRONMENT "XDG_RUNTIME_DIR=/tmp" TIMEOUT 300)

# samples/host: its own instance, device, G-buffer pass and meshes; the GI from the package.
add_test(NAME Package.TheHostSampleBuildsAgainstTheInstalledPackageAndLightsItsRoom
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD=${PROJECT_BINARY_DIR}
                 -DHOST_SOURCE=${PROJECT_SOURCE_DIR}/samples/host
                 -DWORK=${PROJECT_BINARY_DIR}/test-output/PackageHostSample
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -DHOST_FLAGS=${host_flags}
                 -DSAMPLE=ON
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties(Package.TheHostSampleBuildsAgainstTheInstalledPackageAndLightsItsRoom
                     PROPERTIES LABELS gpu ENVIRONMENT "XDG_RUNTIME_DIR=/tmp" TIMEOUT 300)

add_test(NAME Package.AHostAddsTheSourceTreeAsASubdirectoryWithoutCollisions
         COMMAND ${CMAKE_COMMAND} -DHOST_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/subdir_host
                 -DLPV_SOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${PROJECT_BINARY_DIR}/test-output/PackageSubdirectory
                 -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/configure_subdir_host.cmake)
set_tests_properties(Package.AHostAddsTheSourceTreeAsASubdirectoryWithoutCollisions PROPERTIES
                     LABELS unit TIMEOUT 300)

find_package(GTest REQUIRED)
include(GoogleTest)

# Helpers shared by the tests: the GPU fixture (validation on, errors counted), image comparison.
add_library(test_support STATIC support/gpu_fixture.cpp support/image_compare.cpp)
target_include_directories(test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(test_support PUBLIC lpv::engine lpv::assets lpv::gi GTest::gtest)
include(${PROJECT_SOURCE_DIR}/shaders/tests/shaders.cmake)
engine_embed_shaders(test_support NAMESPACE eng::test)
target_compile_definitions(test_support PUBLIC
    TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
    SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
engine_set_warnings(test_support)

# engine_add_test(<name> LABELS <labels> SOURCES <files> [LIBS <libs>] [PROPERTIES <ctest props>])
# Each test case runs as its own ctest test (gtest_discover_tests), labelled for selection:
#   unit - no GPU (null backend, CPU maths)      gpu - runs on the Vulkan device (lavapipe)
# RESOURCE_LOCK: tests that must not run at the same time (two xvfb-run -a can pick the same
# display).
function(engine_add_test name)
    cmake_parse_arguments(ARG "" "RESOURCE_LOCK" "LABELS;SOURCES;LIBS;PROPERTIES" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE test_support GTest::gtest_main ${ARG_LIBS})
    engine_set_warnings(${name})
    set(lock "")
    if(ARG_RESOURCE_LOCK)
        set(lock RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
    endif()
    if("unit" IN_LIST ARG_LABELS)
        set_property(GLOBAL APPEND PROPERTY ENGINE_UNIT_TEST_TARGETS ${name})
    endif()
    gtest_discover_tests(${name}
        PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT "XDG_RUNTIME_DIR=/tmp" ${lock}
                   ${ARG_PROPERTIES}
        DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_dirs)
foreach(dir ${test_dirs})
    if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()

# unit_tests: every executable with unit-labelled tests, so that a build can make just those
# (the sanitize job in .ci/test builds this and gltf_fuzzer, not the GPU tests and programs).
get_property(unit_targets GLOBAL PROPERTY ENGINE_UNIT_TEST_TARGETS)
add_custom_target(unit_tests DEPENDS ${unit_targets})

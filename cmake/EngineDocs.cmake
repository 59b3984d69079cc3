# API reference from the public headers, with Debian's doxygen (.ci/setup installs it):
#
#   cmake --build --preset ci --target lpv_docs      # -> <build>/docs/api/index.html
#
# Inputs: engine/include, modules/direct/include and modules/lpv/include (*.hpp), and
# docs/host-integration.md as the main page where that file exists (checked at configure time:
# re-run cmake after adding it). Settings: docs/Doxyfile.in. lpv_docs is not part of ALL. Without
# doxygen, lpv_docs fails saying how to install it, and so does the test docs_api_reference
# (label unit): CI installs doxygen, so a missing one is an error, not a skip.
#
# The test runs this file as a script (cmake -P, CMAKE_SCRIPT_MODE_FILE set): it builds lpv_docs
# and checks that the index and the class page of eng::rg::RenderGraph were written.
if(CMAKE_SCRIPT_MODE_FILE)
    execute_process(COMMAND ${CMAKE_COMMAND} --build ${LPV_DOCS_BUILD_DIR} --target lpv_docs
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "docs: building lpv_docs failed (${rc})")
    endif()
    foreach(page index.html classeng_1_1rg_1_1RenderGraph.html)
        if(NOT EXISTS ${LPV_DOCS_HTML_DIR}/${page})
            message(FATAL_ERROR "docs: ${LPV_DOCS_HTML_DIR}/${page} was not written")
        endif()
    endforeach()
    message(STATUS "docs: ${LPV_DOCS_HTML_DIR}/index.html")
    return()
endif()

# A host that adds the project with add_subdirectory or FetchContent gets no docs target (as it
# gets no tests or samples).
if(NOT PROJECT_IS_TOP_LEVEL)
    return()
endif()

set(LPV_DOCS_OUTPUT_DIR ${PROJECT_BINARY_DIR}/docs)
set(LPV_DOCS_HTML_DIR ${LPV_DOCS_OUTPUT_DIR}/api)

find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
    set(include_dirs ${PROJECT_SOURCE_DIR}/engine/include
                     ${PROJECT_SOURCE_DIR}/modules/direct/include
                     ${PROJECT_SOURCE_DIR}/modules/lpv/include)
    set(mainpage ${PROJECT_SOURCE_DIR}/docs/host-integration.md)
    set(LPV_DOCS_MAINPAGE "")
    set(inputs ${include_dirs})
    if(EXISTS ${mainpage})
        set(LPV_DOCS_MAINPAGE "\"${mainpage}\"")
        list(APPEND inputs ${mainpage})
    endif()
    # Doxyfile lists: space-separated, each quoted.
    list(JOIN include_dirs "\" \"" LPV_DOCS_INCLUDE_DIRS)
    set(LPV_DOCS_INCLUDE_DIRS "\"${LPV_DOCS_INCLUDE_DIRS}\"")
    list(JOIN inputs "\" \"" LPV_DOCS_INPUT)
    set(LPV_DOCS_INPUT "\"${LPV_DOCS_INPUT}\"")
    configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${LPV_DOCS_OUTPUT_DIR}/Doxyfile @ONLY)

    # From scratch each time, so that no page of a removed header lingers.
    add_custom_target(lpv_docs
        COMMAND ${CMAKE_COMMAND} -E rm -rf ${LPV_DOCS_HTML_DIR}
        COMMAND ${DOXYGEN_EXECUTABLE} ${LPV_DOCS_OUTPUT_DIR}/Doxyfile
        WORKING_DIRECTORY ${LPV_DOCS_OUTPUT_DIR}
        COMMENT "API reference (doxygen) -> ${LPV_DOCS_HTML_DIR}/index.html"
        VERBATIM)
else()
    add_custom_target(lpv_docs
        COMMAND ${CMAKE_COMMAND} -E echo
                "lpv_docs: doxygen not found; install it (apt-get install doxygen, or .ci/setup) and re-run cmake"
        COMMAND ${CMAKE_COMMAND} -E false
        VERBATIM)
endif()

if(ENGINE_BUILD_TESTS)
    add_test(NAME docs_api_reference
             COMMAND ${CMAKE_COMMAND} -DLPV_DOCS_BUILD_DIR=${PROJECT_BINARY_DIR}
                     -DLPV_DOCS_HTML_DIR=${LPV_DOCS_HTML_DIR} -P ${CMAKE_CURRENT_LIST_FILE})
    set_tests_properties(docs_api_reference PROPERTIES LABELS unit TIMEOUT 120)
endif()

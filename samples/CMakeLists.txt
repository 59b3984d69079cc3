file(GLOB sample_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT sample_dirs)
# samples/host is a project of its own, built against the installed package (tests/package).
list(REMOVE_ITEM sample_dirs ${CMAKE_CURRENT_SOURCE_DIR}/host)
foreach(dir ${sample_dirs})
    if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()

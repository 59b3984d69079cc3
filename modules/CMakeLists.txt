# Feature modules, one folder each (modules/<name>/ with its public header in
# modules/<name>/include/<name>/). Every folder with a CMakeLists.txt is added.
file(GLOB module_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT module_dirs)
foreach(dir ${module_dirs})
    if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()

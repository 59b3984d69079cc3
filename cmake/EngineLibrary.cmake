# engine_add_library(<target> EXPORT <name> [INCLUDE <dir>] SOURCES <files>...)
#   One of the project's libraries: lpv::<name> as its alias and its installed name, STATIC or
#   SHARED as BUILD_SHARED_LIBS says, <dir> (default: include/ beside the CMakeLists.txt) as its
#   public headers in the build tree and include/lpv once installed, the project's warnings.
function(engine_add_library target)
    cmake_parse_arguments(ARG "" "EXPORT;INCLUDE" "SOURCES" ${ARGN})
    if(NOT ARG_INCLUDE)
        set(ARG_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    endif()
    add_library(${target} ${ARG_SOURCES})
    add_library(lpv::${ARG_EXPORT} ALIAS ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_EXPORT})
    target_include_directories(${target} PUBLIC
        $<BUILD_INTERFACE:${ARG_INCLUDE}>
        $<INSTALL_INTERFACE:${LPV_INSTALL_INCLUDEDIR}>)
    engine_set_warnings(${target})
endfunction()

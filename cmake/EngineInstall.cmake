# cmake --install: the libraries, their headers and the lpv CMake package, so that a host writes
#
#   find_package(lpv 0.1 CONFIG REQUIRED)
#   target_link_libraries(host PRIVATE lpv::gi)
#
# Targets: lpv::engine (core), lpv::direct (direct lighting), lpv::gi_core (LPV maths and CPU
# reference, needing only lpv::util: GLM and {fmt}), lpv::gi (the GI module, which needs the
# engine but not lpv::direct). The SPIR-V is embedded in the libraries: nothing to find at
# run time. lpv::assets (glTF, image files, window) and the programs stay in the build tree: a
# host has its own. docs: README, "Using it from another project".
include(CMakePackageConfigHelpers)

set(LPV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/lpv)

install(TARGETS lpv_util lpv_engine lpv_direct lpv_gi_core lpv_gi
        EXPORT lpvTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Public headers. engine/platform/window.hpp and the glTF and image-file headers belong to
# lpv::assets, which is not installed.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/include/engine
        DESTINATION ${LPV_INSTALL_INCLUDEDIR}
        PATTERN "window.hpp" EXCLUDE PATTERN "gltf.hpp" EXCLUDE PATTERN "image_files.hpp" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/modules/direct/include/direct
                  ${PROJECT_SOURCE_DIR}/modules/lpv/include/lpv
        DESTINATION ${LPV_INSTALL_INCLUDEDIR})
# The C/GLSL header that lpv/lpv_math.hpp wraps, beside it.
install(FILES ${PROJECT_SOURCE_DIR}/shaders/include/lpv/lpv_math.h
        DESTINATION ${LPV_INSTALL_INCLUDEDIR}/lpv)

install(EXPORT lpvTargets NAMESPACE lpv:: DESTINATION ${LPV_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/lpvConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/lpvConfig.cmake
                              INSTALL_DESTINATION ${LPV_INSTALL_CMAKEDIR})
# 0.x: a minor version may break the interface, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lpvConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lpvConfig.cmake ${PROJECT_BINARY_DIR}/lpvConfigVersion.cmake
        DESTINATION ${LPV_INSTALL_CMAKEDIR})

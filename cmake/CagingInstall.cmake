# Installation: `cmake --install build --prefix P` puts into P
#   lib/libcaging_<module>.a          the static libraries that were built
#   include/caging/...                their public headers
#   bin/caging                        the program
#   lib/cmake/caging/                 find_package(caging): caging::core, caging::importers, caging::planners,
#                                     caging::validation, caging::reports (those built)
#   lib/pkgconfig/caging.pc           the core library for pkg-config
# Included from the top-level CMakeLists.txt after every module's directory.
# tests/install/run_install_test.cmake (ctest install_package) checks all of it.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CAGING_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/caging" CACHE STRING
    "Where cmake --install puts cagingConfig.cmake (relative to the prefix)")
set(CAGING_INSTALL_PKGCONFIGDIR "${CMAKE_INSTALL_LIBDIR}/pkgconfig" CACHE STRING
    "Where cmake --install puts caging.pc (relative to the prefix)")

# One export set per module (component), so that find_package(caging COMPONENTS core)
# defines caging::core alone and needs none of the physics or rendering packages.
# The target caging_<m> is imported as caging::<m> (EXPORT_NAME); its headers are
# <its source dir>/include.
set(CAGING_INSTALLED_COMPONENTS "")
foreach(_caging_module IN ITEMS core importers planners validation reports)
  set(_caging_target caging_${_caging_module})
  if(NOT TARGET ${_caging_target})
    continue()
  endif()
  list(APPEND CAGING_INSTALLED_COMPONENTS ${_caging_module})
  set_target_properties(${_caging_target} PROPERTIES EXPORT_NAME ${_caging_module})
  string(SUBSTRING ${_caging_module} 0 1 _caging_first)
  string(TOUPPER ${_caging_first} _caging_first)
  string(SUBSTRING ${_caging_module} 1 -1 _caging_rest)
  set(_caging_export caging${_caging_first}${_caging_rest}Targets)  # cagingCoreTargets, ...

  install(TARGETS ${_caging_target} EXPORT ${_caging_export}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  get_target_property(_caging_source_dir ${_caging_target} SOURCE_DIR)
  install(DIRECTORY ${_caging_source_dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
  install(EXPORT ${_caging_export} NAMESPACE caging:: DESTINATION ${CAGING_INSTALL_CMAKEDIR})
endforeach()

install(TARGETS caging RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The config finds, per component loaded, what the exported link interfaces name
# (static libraries: their PRIVATE dependencies as $<LINK_ONLY:...>); TetGen is
# looked for first where it was found for this build.
get_filename_component(CAGING_TETGEN_LIBRARY_DIR "${TETGEN_LIBRARY}" DIRECTORY)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/cagingConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cmake/cagingConfig.cmake
  INSTALL_DESTINATION ${CAGING_INSTALL_CMAKEDIR})
# 0.y: a new minor version may change the API, so only the same major.minor matches.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/cagingConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/cagingConfig.cmake ${PROJECT_BINARY_DIR}/cmake/cagingConfigVersion.cmake
  DESTINATION ${CAGING_INSTALL_CMAKEDIR})

# caging.pc: relocatable (the prefix is found from the .pc file's own directory,
# since `cmake --install --prefix P` chooses P after configuration). The library
# is static, so what it needs to link is in Requires and Libs, not *.private:
# plain `pkg-config --cflags --libs caging` links.
file(RELATIVE_PATH CAGING_PC_PREFIX_FROM_PCFILEDIR "/prefix/${CAGING_INSTALL_PKGCONFIGDIR}" "/prefix")
string(REGEX REPLACE "/$" "" CAGING_PC_PREFIX_FROM_PCFILEDIR "${CAGING_PC_PREFIX_FROM_PCFILEDIR}")
set(CAGING_PC_TETGEN_LIBS "-ltet")
if(NOT CAGING_TETGEN_LIBRARY_DIR IN_LIST CMAKE_CXX_IMPLICIT_LINK_DIRECTORIES)
  set(CAGING_PC_TETGEN_LIBS "-L${CAGING_TETGEN_LIBRARY_DIR} -ltet")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/caging.pc.in ${PROJECT_BINARY_DIR}/cmake/caging.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cmake/caging.pc DESTINATION ${CAGING_INSTALL_PKGCONFIGDIR})

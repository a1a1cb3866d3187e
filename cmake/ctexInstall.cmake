# SPDX-License-Identifier: MIT
# What `cmake --install` puts under the prefix (GNUInstallDirs):
#   include/ctex/*.h (+ bake/**)   public headers; no flatc output (no public header needs it)
#   lib/libctex.a, libctex.so*     the runtime, static and shared (SONAME libctex.so.MAJOR)
#   lib/libctex_bake*.a, bin/ctex-bake   the baker, when built
#   lib/cmake/ctex/                find_package(ctex): ctex::runtime (static),
#                                  ctex::runtime_shared, ctex::bake, ctex::bake_tools
#   lib/pkgconfig/ctex.pc          the shared runtime; ctex-static.pc links libctex.a
# Every path in the installed files is relative to the prefix, so `--prefix` at install time works.
include(CMakePackageConfigHelpers)

set(CTEX_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ctex)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ctex DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "bake" EXCLUDE)
install(TARGETS ctex_runtime ctex_runtime_shared EXPORT ctexRuntimeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ctexRuntimeTargets NAMESPACE ctex:: DESTINATION ${CTEX_CMAKE_DIR})

if(TARGET ctex_bake)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ctex/bake
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ctex FILES_MATCHING PATTERN "*.h")
  # The baker's sources include the generated schema header through ctex_schema; its users need
  # only what it links (FlatBuffers), so the exported ctex::schema has no include directory.
  get_target_property(ctex_schema_dirs ctex_schema INTERFACE_INCLUDE_DIRECTORIES)
  set_property(TARGET ctex_schema PROPERTY INTERFACE_INCLUDE_DIRECTORIES
                                           "$<BUILD_INTERFACE:${ctex_schema_dirs}>")
  set_target_properties(ctex_schema PROPERTIES EXPORT_NAME schema)
  set_target_properties(ctex_bake PROPERTIES EXPORT_NAME bake)
  set_target_properties(ctex_bake_tools PROPERTIES EXPORT_NAME bake_tools)
  install(TARGETS ctex_bake ctex_bake_tools ctex_schema EXPORT ctexBakeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(TARGETS ctex-bake RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT ctexBakeTargets NAMESPACE ctex:: DESTINATION ${CTEX_CMAKE_DIR})
  set(CTEX_INSTALLED_BAKER ON)
else()
  set(CTEX_INSTALLED_BAKER OFF)
endif()

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/ctexConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cmake/ctexConfig.cmake
                              INSTALL_DESTINATION ${CTEX_CMAKE_DIR})
# 0.x: a minor version may change the API, so only the same MAJOR.MINOR satisfies a request.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/ctexConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/ctexConfig.cmake
              ${PROJECT_BINARY_DIR}/cmake/ctexConfigVersion.cmake
        DESTINATION ${CTEX_CMAKE_DIR})

# pkg-config: the prefix is found from the .pc file's own place (${pcfiledir}), so the files stay
# right whatever --prefix the install is given.
set(CTEX_PC_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(IS_ABSOLUTE ${CMAKE_INSTALL_LIBDIR})
  message(FATAL_ERROR "ctex: the pkg-config files need a CMAKE_INSTALL_LIBDIR relative to the prefix")
endif()
file(RELATIVE_PATH CTEX_PC_TO_PREFIX /prefix/${CTEX_PC_DIR} /prefix)
string(REGEX REPLACE "/$" "" CTEX_PC_TO_PREFIX "${CTEX_PC_TO_PREFIX}")
foreach(pc ctex ctex-static)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/${pc}.pc.in ${PROJECT_BINARY_DIR}/cmake/${pc}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/cmake/${pc}.pc DESTINATION ${CTEX_PC_DIR})
endforeach()

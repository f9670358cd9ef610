# cmake --install: the executable, the libraries, headers and a CMake package config so other
# projects can find_package(ballast) and link ballast::engine.
include(CMakePackageConfigHelpers)
install(TARGETS engine io decomposition ballast_warnings ballast_optimize
        EXPORT ballastTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ballast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(module engine io decomposition)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ballast/${module}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT ballastTargets NAMESPACE ballast:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ballast)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ballastConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ballastConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ballast)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ballastConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ballastConfig.cmake ${PROJECT_BINARY_DIR}/ballastConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ballast)

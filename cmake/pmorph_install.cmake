include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(DIRECTORY include/pmorph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS pmorph EXPORT pmorphTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS pmorph_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT pmorphTargets NAMESPACE pmorph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pmorph)
configure_package_config_file(cmake/pmorphConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/pmorphConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pmorph)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pmorphConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pmorphConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/pmorphConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pmorph)

# CMake install/export so another project can find_package(gustmc) and link gustmc::engine.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(_gustmc_export_targets gustmc_engine gustmc_kernels)
if(GUSTMC_CUDA)
  list(APPEND _gustmc_export_targets gustmc_kernels_cuda)
endif()
# Exported as gustmc::engine, gustmc::kernels (the names of the in-tree aliases).
set_target_properties(gustmc_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(gustmc_kernels PROPERTIES EXPORT_NAME kernels)
if(GUSTMC_CUDA)
  set_target_properties(gustmc_kernels_cuda PROPERTIES EXPORT_NAME kernels_cuda)
endif()
install(TARGETS ${_gustmc_export_targets} EXPORT gustmcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS gustmc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine/include/gustmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY kernels/include/gustmc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})  # plan headers use them
install(EXPORT gustmcTargets NAMESPACE gustmc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gustmc)
configure_package_config_file(cmake/gustmcConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gustmcConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gustmc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gustmcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gustmcConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gustmcConfigVersion.cmake
              cmake/FindRandom123.cmake
              cmake/FindFFTW3F.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gustmc)

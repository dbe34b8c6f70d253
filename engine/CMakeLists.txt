# engine/: physics and orchestration (spec, spectra, segmentation, plans, ensembles, HDF5, analysis,
# CLI). Public headers in engine/include/gustmc carry no xsimd or CUDA types.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/gustmc/version.hpp @ONLY)

file(GLOB _engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(gustmc_engine STATIC ${_engine_sources})
add_library(gustmc::engine ALIAS gustmc_engine)
gustmc_target_settings(gustmc_engine)
target_include_directories(gustmc_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(gustmc_engine
  PUBLIC gustmc_kernels OpenMP::OpenMP_CXX Threads::Threads
  PRIVATE Eigen3::Eigen Boost::headers hdf5::hdf5 tomlplusplus::tomlplusplus Random123::Random123
          FFTW3::fftw3f)
if(GUSTMC_CUDA)
  target_link_libraries(gustmc_engine PUBLIC gustmc_kernels_cuda)
endif()

file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(gustmc ${_cli_sources})
gustmc_target_settings(gustmc)
target_link_libraries(gustmc PRIVATE gustmc_engine CLI11::CLI11 tomlplusplus::tomlplusplus)
set_target_properties(gustmc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

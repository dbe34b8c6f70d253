# gustmc: batch Monte-Carlo generator of Dryden / von Karman gust histories (Beal 1993, MIL-F-8785C).
cmake_minimum_required(VERSION 3.25)
project(gustmc VERSION 0.1.0 DESCRIPTION "Batch atmospheric-turbulence (gust) generator" LANGUAGES C CXX)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

# ---- options (all GUSTMC_*) --------------------------------------------------------------------
include(CheckLanguage)
check_language(CUDA)
if(CMAKE_CUDA_COMPILER)
  set(_gustmc_cuda_default ON)
else()
  set(_gustmc_cuda_default OFF)
endif()
option(GUSTMC_CUDA "Build the CUDA backend (auto-on when nvcc is found; no GPU needed to build)"
       ${_gustmc_cuda_default})
option(GUSTMC_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(GUSTMC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(GUSTMC_BUILD_EXAMPLES "Build the examples (also run as tests)" ${PROJECT_IS_TOP_LEVEL})
option(GUSTMC_PYTHON "Build the Python module gustmc._gustmc (nanobind; pip install . turns it on)" OFF)
option(GUSTMC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(GUSTMC_CPU_ARCHS "sse2;avx2;avx512" CACHE STRING
    "x86-64 kernel architectures compiled side by side and chosen at run time (sse2 is the baseline)")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---- dependencies: Debian packages, found, never downloaded -----------------------------------
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(xsimd 8.1 REQUIRED)
if(NOT TARGET xtl)
  # Debian's xsimd 8.1 config names "xtl" as a link dependency; gustmc uses no xtl feature.
  add_library(xtl INTERFACE IMPORTED)
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)              # Boost.Math: incomplete beta, Bessel K, quadrature
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Random123 REQUIRED)               # cmake/FindRandom123.cmake (header-only, no config)
find_package(FFTW3F REQUIRED)                  # cmake/FindFFTW3F.cmake: batched Welch periodograms
find_package(Threads REQUIRED)
if(GUSTMC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(GUSTMC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

if(GUSTMC_CUDA)
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    # Explicit, never "native": build machines have no GPU. 90 = H100/H200.
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
endif()

include(GustmcTargetSettings)

# Provenance compiled into the binary (written to every output file).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                OUTPUT_VARIABLE GUSTMC_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GUSTMC_GIT_COMMIT)
  set(GUSTMC_GIT_COMMIT "unknown")
endif()

add_subdirectory(kernels)
add_subdirectory(engine)
if(GUSTMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GUSTMC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(GUSTMC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GUSTMC_PYTHON)
  add_subdirectory(python)
endif()

include(GustmcInstall)

message(STATUS "gustmc ${PROJECT_VERSION} (${GUSTMC_GIT_COMMIT}): build type ${CMAKE_BUILD_TYPE}, "
               "CPU archs [${GUSTMC_CPU_ARCHS}], CUDA ${GUSTMC_CUDA} (archs "
               "${CMAKE_CUDA_ARCHITECTURES}), tests ${GUSTMC_BUILD_TESTS}, "
               "benchmarks ${GUSTMC_BUILD_BENCHMARKS}, examples ${GUSTMC_BUILD_EXAMPLES}, "
               "python ${GUSTMC_PYTHON}")

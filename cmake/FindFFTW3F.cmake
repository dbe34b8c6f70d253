# FFTW 3, single precision (Debian libfftw3-dev ships pkg-config files but no CMake config).
find_path(FFTW3F_INCLUDE_DIR NAMES fftw3.h)
find_library(FFTW3F_LIBRARY NAMES fftw3f)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(FFTW3F REQUIRED_VARS FFTW3F_LIBRARY FFTW3F_INCLUDE_DIR)
if(FFTW3F_FOUND AND NOT TARGET FFTW3::fftw3f)
  add_library(FFTW3::fftw3f UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3f PROPERTIES IMPORTED_LOCATION "${FFTW3F_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${FFTW3F_INCLUDE_DIR}")
endif()

# The Python package's extension module gustmc._gustmc (nanobind), linked against the library
# targets (gustmc::app and the layers below it, not the CLI). The kernels keep their own
# optimization and per-arch flags (kernels/CMakeLists.txt); nanobind builds only the bindings
# with -Os. `pip install .` (pyproject.toml, scikit-build-core) installs it with the pure-Python
# part python/gustmc/; a plain CMake build with -DGUSTMC_PYTHON=ON puts both under
# <build>/python/gustmc (PYTHONPATH=<build>/python).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
if(NOT nanobind_DIR AND NOT nanobind_ROOT)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                  OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE _nb_rc ERROR_QUIET)
  if(NOT _nb_rc EQUAL 0)
    message(FATAL_ERROR "GUSTMC_PYTHON: ${Python_EXECUTABLE} has no nanobind "
                        "(pip install nanobind, or -DPython_EXECUTABLE=<a python that has it>)")
  endif()
endif()
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_gustmc NB_STATIC src/gustmc_module.cpp)
target_compile_features(_gustmc PRIVATE cxx_std_20)
target_compile_options(_gustmc PRIVATE -Wall -Wextra)
target_link_libraries(_gustmc PRIVATE gustmc_app Python::NumPy)

if(SKBUILD)
  install(TARGETS _gustmc LIBRARY DESTINATION gustmc COMPONENT python)
else()
  # An importable package in the build tree: the module beside a copy of python/gustmc/.
  set(_pkg ${PROJECT_BINARY_DIR}/python/gustmc)
  set_target_properties(_gustmc PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_pkg})
  add_custom_target(gustmc_python_package ALL
                    COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/gustmc ${_pkg}
                    DEPENDS _gustmc COMMENT "gustmc Python package in ${_pkg}")
endif()

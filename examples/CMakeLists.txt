# Each examples/*.cpp is built and, with tests on, run as a CTest (label "example"): examples check
# their own answer and exit non-zero when it is wrong.
file(GLOB _examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS _examples)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  gustmc_target_settings(example_${name})
  target_link_libraries(example_${name} PRIVATE gustmc_engine OpenMP::OpenMP_CXX)
  set_target_properties(example_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  if(GUSTMC_BUILD_TESTS)
    add_test(NAME example.${name} COMMAND example_${name} WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties(example.${name} PROPERTIES LABELS example TIMEOUT 300)
  endif()
endforeach()

# example.plot_gustmc: examples/plot_gustmc.py drawn from two small analysed ensembles made by the
# test itself (plot_gustmc_test.cmake). Skipped, not failed, where no python3 with numpy, h5py and
# matplotlib exists; GUSTMC_PLOT_PYTHON names an interpreter to try first.
if(GUSTMC_BUILD_TESTS)
  set(GUSTMC_PLOT_PYTHON "" CACHE FILEPATH "python3 with numpy, h5py and matplotlib for example.plot_gustmc")
  find_program(_gustmc_path_python3 NAMES python3)
  set(_plot_pythons ${GUSTMC_PLOT_PYTHON} ${_gustmc_path_python3} /usr/bin/python3)
  string(REPLACE ";" "|" _plot_pythons "${_plot_pythons}")  # one argument through add_test
  add_test(NAME example.plot_gustmc
           COMMAND ${CMAKE_COMMAND} -DGUSTMC=$<TARGET_FILE:gustmc>
                   -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/plot_gustmc.py
                   -DLAYOUT_TEST=${CMAKE_CURRENT_SOURCE_DIR}/plot_gustmc_layout_test.py
                   -DWORK=${PROJECT_BINARY_DIR}/examples/plot_gustmc_test
                   "-DPYTHONS=${_plot_pythons}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_gustmc_test.cmake)
  set_tests_properties(example.plot_gustmc PROPERTIES LABELS example TIMEOUT 240
                       SKIP_REGULAR_EXPRESSION "SKIP: ")
endif()

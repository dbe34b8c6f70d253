# CTest example.plot_gustmc: makes two small analysed ensembles (von Karman SoS and Dryden exact
# filter) with the gustmc binary, draws every figure of examples/plot_gustmc.py from them and
# checks that each PNG is a non-empty PNG and that the datasets of the current /analysis layout
# reached them (psd_expected, rate_sos_per_ft, the loads output pitch_rate, psd_n0_sampled_per_s:
# the script prints what it draws); also checks the script's clear errors for a file
# without /analysis and for a file that is not HDF5. Every figure passes the layout check
# (--check-layout: no text outside the canvas, no legend over the data; the check itself is shown
# to fail clipped figures by plot_gustmc_layout_test.py, run first); a second run draws a chosen
# subset (--figures) from one file, with the single-file spectra figure and exceedance per hour
# against levels in ft/s. Prints "SKIP:" (the test's
# SKIP_REGULAR_EXPRESSION) when no python3 with numpy, h5py and matplotlib is found.
#   cmake -DGUSTMC=<gustmc binary> -DSCRIPT=<plot_gustmc.py> -DWORK=<scratch dir>
#         [-DLAYOUT_TEST=<plot_gustmc_layout_test.py>]
#         "-DPYTHONS=<candidate interpreters, separated by |>" -P plot_gustmc_test.cmake
cmake_minimum_required(VERSION 3.20)
foreach(v GUSTMC SCRIPT WORK PYTHONS)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "plot_gustmc_test.cmake: -D${v}=... missing")
  endif()
endforeach()

# The first interpreter that imports all three modules (a pyenv python3 on PATH may lack them
# while /usr/bin/python3 has Debian's).
set(python "")
string(REPLACE "|" ";" PYTHONS "${PYTHONS}")
foreach(p IN LISTS PYTHONS)
  if(p AND EXISTS "${p}")
    execute_process(COMMAND "${p}" -c "import numpy, h5py, matplotlib"
                    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(python "${p}")
      break()
    endif()
  endif()
endforeach()
if(NOT python)
  message("SKIP: no python3 with numpy, h5py and matplotlib among [${PYTHONS}] (.ci/setup.sh installs them)")
  return()
endif()
message(STATUS "python: ${python}")

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run_checked what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

# Small but complete: 48 realizations x 20,000 ft at Dx = 4 ft; u, v, w (v to check a third
# PSD panel and the components the exceedance figure leaves out) and the example-747 loads model
# (the run's default), 2 threads.
set(common --set run.realizations=48 --set run.length_ft=20000 --set run.threads=2
           "--set=run.components=[\"u\",\"v\",\"w\"]" --set output.fsync=false --force)
run_checked("gustmc run (von Karman)" "${GUSTMC}" run ${common} -o vk.h5)
run_checked("gustmc run (Dryden)" "${GUSTMC}" run ${common} --set turbulence.model=dryden
            --set generator.method=dryden-exact --set generator.rate_method=filter -o dryden.h5)
# A file without /analysis, for the error message check.
run_checked("gustmc run (no analysis)" "${GUSTMC}" run --set run.realizations=16
            --set run.length_ft=4000 --set analysis.enabled=false --set output.fsync=false
            --set run.components=[\"u\",\"w\"] --set loads.model=none --force -o bare.h5)
run_checked("gustmc discrete-gust" "${GUSTMC}" discrete-gust --set discrete_gust.f_g=1
            --set discrete_gust.gradient_count=6 --force -o gusts.h5)
run_checked("gustmc analyze vk.h5" "${GUSTMC}" analyze vk.h5 --in-place)
run_checked("gustmc analyze dryden.h5" "${GUSTMC}" analyze dryden.h5 --in-place)

# A stand-in for the output of bench/beal_tradeoff (same table layout, two deltas and one SIMD row).
file(WRITE "${WORK}/beal.txt" [=[
# Beal (1993) Figs. 2-4 reproduced: K = 99, Dx = 10 ft, 5001 samples, 2 seeds, min of 1 runs

## component u: exact-libm (scalar) 1.000 ms per function
| method | delta [rad] | time / exact | saving | err / sigma (mean) | [min, max] |
|---|---|---|---|---|---|
| beal-small-angle (scalar) | 0.05 | 1.100 | -10.0 % | 0.0008 % | [0.0007, 0.0009] % |
| beal-small-angle (scalar) | 0.10 | 0.930 | 7.0 % | 0.0054 % | [0.005, 0.006] % |
| exact-simd fp32 (SIMD) | - | 0.050 | 95.0 % | 1e-05 % | [1e-05, 1e-05] % |

## component w: exact-libm (scalar) 1.000 ms per function
| method | delta [rad] | time / exact | saving | err / sigma (mean) | [min, max] |
|---|---|---|---|---|---|
| beal-small-angle (scalar) | 0.05 | 1.300 | -30.0 % | 0.0007 % | [0.0006, 0.0008] % |
| beal-small-angle (scalar) | 0.10 | 1.150 | -15.0 % | 0.0048 % | [0.004, 0.005] % |
| exact-simd fp32 (SIMD) | - | 0.060 | 94.0 % | 1e-05 % | [1e-05, 1e-05] % |
]=])

if(DEFINED LAYOUT_TEST)
  run_checked("plot_gustmc_layout_test.py" "${python}" "${LAYOUT_TEST}")
  message(STATUS "${last_output}")
endif()

run_checked("plot_gustmc.py" "${python}" "${SCRIPT}" vk.h5 dryden.h5 gusts.h5 --out figs --beal-csv beal.txt
            --check-layout)
message(STATUS "${last_output}")
foreach(png fig1_6_spectra fig5_histories fig7_sample_hold fig2_4_beal_tradeoff psd_vk psd_dryden
            exceedance loads_exceedance discrete_gust_gusts)
  set(f "${WORK}/figs/${png}.png")
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "plot_gustmc.py wrote no ${png}.png")
  endif()
  file(SIZE "${f}" size)
  file(READ "${f}" magic LIMIT 8 HEX)
  if(size LESS 2000 OR NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${png}.png is not a drawn PNG (${size} bytes, starts ${magic})")
  endif()
endforeach()

# The datasets of the current /analysis layout reach the figures (the script prints what it draws):
# the chi-square band around psd_expected for the Gaussian (Dryden) file and none for the SoS line
# spectrum; MC / gustmc's SoS prediction (rate_sos_per_ft) at 0 sigma for the SoS file; the loads
# outputs delta_nz and pitch_rate with the PSD method's sampled-at-dt N0.
set(expect
    "psd_dryden.png: bins inside the 99 % [^:]*psd_expected: u [0-9.]+ %"
    "psd_vk.png: no [^\n]*SoS line spectrum"
    "u [|] [^|\n]*sos-[a-z-]+ K = 100 [|] 0 [^|\n]* [|] [0-9]+ [|] [0-9.]+ [|] [0-9.]+ [|] [0-9.]+ [|] [0-9.]+"
    "dryden.h5 delta_nz [[]g[]]: sigma [^\n]*sampled [0-9.]+/s"
    "vk.h5 pitch_rate [[]rad/s[]]: sigma"
    "vertical delta_nz [[]g[]]: critical H [0-9.]+ ft, U_ds [0-9.]+ ft/s TAS, increment [0-9.]+, design 1 g"
    "loads_exceedance.png: panels vk.h5 delta_nz, vk.h5 pitch_rate, dryden.h5 delta_nz, dryden.h5 pitch_rate")
foreach(re IN LISTS expect)
  if(NOT last_output MATCHES "${re}")
    message(FATAL_ERROR "plot_gustmc.py output lacks /${re}/:\n${last_output}")
  endif()
endforeach()

# A chosen subset from one file: the one-panel spectra figure (whose title once ran off the
# canvas), exceedance per hour against levels in ft/s, the loads of one file; nothing else.
run_checked("plot_gustmc.py --figures" "${python}" "${SCRIPT}" vk.h5 --out figs_one --check-layout
            --figures spectra,exceedance,loads --exceedance-rate hour --exceedance-levels physical)
file(GLOB drawn RELATIVE "${WORK}/figs_one" "${WORK}/figs_one/*.png")
list(SORT drawn)
if(NOT drawn STREQUAL "exceedance.png;fig1_6_spectra.png;loads_exceedance.png")
  message(FATAL_ERROR "--figures spectra,exceedance,loads drew [${drawn}]:\n${last_output}")
endif()
if(NOT last_output MATCHES "note fig1_6_spectra.png: no Dryden" OR
   NOT last_output MATCHES "loads_exceedance.png: panels vk.h5 delta_nz, vk.h5 pitch_rate\n")
  message(FATAL_ERROR "single-file run: unexpected output:\n${last_output}")
endif()
execute_process(COMMAND "${python}" "${SCRIPT}" vk.h5 --out figs2 --figures spectra,psdd
                WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--figures 'spectra,psdd': unknown psdd; allowed: all or a list of spectra")
  message(FATAL_ERROR "--figures with an unknown name: expected exit 2 and the list, got ${rc}:\n${out}${err}")
endif()

# The clear errors: exit status 2 and a message that says what to do.
execute_process(COMMAND "${python}" "${SCRIPT}" bare.h5 --out figs2 WORKING_DIRECTORY "${WORK}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "has no /analysis group; run `gustmc analyze bare.h5 --in-place`")
  message(FATAL_ERROR "file without /analysis: expected exit 2 and the hint, got ${rc}:\n${out}${err}")
endif()
execute_process(COMMAND "${python}" "${SCRIPT}" beal.txt --out figs2 WORKING_DIRECTORY "${WORK}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "cannot be opened as an HDF5 file")
  message(FATAL_ERROR "non-HDF5 file: expected exit 2 and the message, got ${rc}:\n${out}${err}")
endif()
message(STATUS "plot_gustmc: 9 figures drawn with a clean layout, psd_expected / rate_sos_per_ft / every loads output / sampled N0 / the critical gusts used, a chosen subset per hour in ft/s, the error messages checked")

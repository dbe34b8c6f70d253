#!/usr/bin/env bash
# One command does all the set-up on a fresh machine:
#   bash .ci/bootstrap.sh main   install deps, build, install the Python package, run the main job
#   bash .ci/bootstrap.sh test   install deps, build, run the whole test suite (CTest, then pytest)
# Extra arguments after "main" go to the gustmc command line.
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-test}
shift || true
bash .ci/setup.sh
build=${GUSTMC_BUILD_DIR:-build/release}
jobs=${GUSTMC_JOBS:-$(nproc)}
mkdir -p "$(dirname "$build")"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
case "$what" in
  main)
    cmake --build "$build" -j "$jobs" --target gustmc
    bash .ci/python.sh install "$build"   # the Python package, into $build/venv
    # Default: the built-in loads-study ensemble (gustmc run --print-default), written to the build dir.
    (($#)) || set -- run --force -o "$build/gustmc_ensemble.h5"
    "$build/gustmc" "$@"
    ;;
  test)
    cmake --build "$build" -j "$jobs"
    export OMP_PROC_BIND=${OMP_PROC_BIND:-true} OMP_PLACES=${OMP_PLACES:-cores}
    ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 1200
    bash .ci/python.sh test "$build"      # the Python package: pip install . into $build/venv, pytest
    ;;
  *)
    echo "usage: bash .ci/bootstrap.sh main|test [gustmc args...]" >&2
    exit 2
    ;;
esac

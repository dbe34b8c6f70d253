#!/usr/bin/env bash
# The Python package: a virtual environment under the build folder (python3 here may be pyenv's,
# not Debian's, so numpy, h5py, pytest, nanobind and scikit-build-core come from PyPI into it),
# `pip install .` into it (the extension built in <build>/python-build, so a re-run is
# incremental), then, with "test", its tests against the CLI of the same build.
#   bash .ci/python.sh install BUILD_DIR
#   bash .ci/python.sh test BUILD_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:?install|test}
build=$(realpath -m "${2:?build dir}")
venv=$build/venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
fi
py=$venv/bin/python
export PIP_DISABLE_PIP_VERSION_CHECK=1
if ! "$py" -c "import numpy, h5py, pytest, nanobind, scikit_build_core, matplotlib" 2>/dev/null; then
  "$py" -m pip install -q numpy h5py pytest nanobind scikit-build-core matplotlib
fi
# No build isolation: the build uses the venv's nanobind, scikit-build-core and NumPy headers.
"$py" -m pip install -q --no-build-isolation -C build-dir="$build/python-build" .
case "$what" in
  install)
    echo "gustmc Python package installed into $venv (activate: . $venv/bin/activate)"
    ;;
  test)
    # Run from outside the source tree, so that `import gustmc` is the installed package.
    root=$PWD
    cd "$build"
    GUSTMC_CLI=$build/gustmc "$py" -m pytest -q -p no:cacheprovider \
      "$root/python/tests" "$root/examples/python"
    # The editable install for development (same incremental build dir): the package then
    # imports from the source tree and still generates.
    "$py" -m pip install -q --no-build-isolation -e "$root" -C build-dir="$build/python-build"
    "$py" -c "import gustmc, os, sys
f = os.path.realpath(gustmc.__file__)
if not f.startswith(os.path.realpath('$root/python/gustmc')): sys.exit('editable install imports ' + f)
h = gustmc.Plan(components='w', realizations=2, length_ft=4000).generate(seed=1, realizations=range(2))
assert h['w'].shape == (2, 1000), h['w'].shape
print('gustmc editable install: imports', f)"
    ;;
  *)
    echo "usage: bash .ci/python.sh install|test BUILD_DIR" >&2
    exit 2
    ;;
esac

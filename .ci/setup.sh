#!/usr/bin/env bash
# Installs gustmc's build and run dependencies from Debian packages (non-interactive, idempotent).
set -euo pipefail
pkgs=(cmake g++ make git pkg-config
      libxsimd-dev librandom123-dev libhdf5-dev hdf5-tools libeigen3-dev libboost-dev
      libcli11-dev libtomlplusplus-dev libgtest-dev libbenchmark-dev libfftw3-dev
      python3 python3-numpy python3-h5py python3-matplotlib python3-venv python3-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "gustmc setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

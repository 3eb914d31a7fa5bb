#!/usr/bin/env bash
# Installs every package towsim needs on Debian bookworm (run as root or with sudo).
set -euo pipefail
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  g++ cmake ninja-build git pkg-config \
  libeigen3-dev libhdf5-dev libtbb-dev catch2 libyaml-cpp-dev libcli11-dev \
  libboost-dev librandom123-dev libnlopt-dev libopenmpi-dev openmpi-bin \
  python3 python3-h5py python3-numpy python3-matplotlib python3-pil python3-pandas python3-xarray python3-h5netcdf \
  python3-netcdf4 python3-dev pybind11-dev >/dev/null
echo "towsim dependencies installed."

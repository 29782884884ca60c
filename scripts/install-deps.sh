#!/usr/bin/env bash
# Install what msp needs on Debian 12, and only what is missing (idempotent).
# Usage: scripts/install-deps.sh [--render]   (as root, or with sudo available)
#   --render  also f3d, xvfb and xauth: headless PNG renderings of msp's glTF files (the
#             README's first command and scripts/make-pictures.sh; not needed to build or test)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libopenmesh-dev libosd-dev libtinygltf-dev libceres-dev
  libgtest-dev libgmock-dev libsuitesparse-dev libcli11-dev nlohmann-json3-dev libbenchmark-dev
  libstb-dev  # PNG encoding of glTF textures (io/gltf_writer.cpp)
  # Extended precision where double runs out (core/precision.h; the hyperbolic loop holonomies,
  # atlas/hyperbolic/dd_sl2.h): QD's double-double and MPFR (with GMP).
  libqd-dev libmpfr-dev libgmp-dev
  # CHOLMOD uses whatever libblas.so.3 points to; Ceres pulls in the generic ATLAS. OpenBLAS
  # takes over the alternative and makes the flow's factorisations ~1.6x faster (bench/).
  libopenblas0-pthread
  # OpenCASCADE 7.6: STEP and IGES export of the fitted spline (io/step_writer.cpp, io/cad_shell.cpp;
  # TKSTEP and TKIGES are in libocct-data-exchange-dev; optional at build time,
  # but installed so CI builds and tests it). OCCT's CMake config needs libtbb-dev,
  # which msp's CLI also uses itself (--threads: tbb::global_control), so it is required.
  libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-visualization-dev libocct-ocaf-dev libtbb-dev
  # The Python module msp (python/, docs/python.md) and its tests: pybind11, Debian's Python 3
  # headers and NumPy (optional at build time: MSP_BUILD_PYTHON is ON where they are found).
  pybind11-dev python3-dev python3-numpy
)
if [ "${1:-}" = "--render" ]; then
  packages+=(f3d xvfb xauth librsvg2-bin)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian 12 packages wavetank needs, only those missing. Idempotent.
# Run as root (or with sudo available). Safe to run repeatedly.
set -euo pipefail
packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libopencv-dev            # video: calibration, segmentation, codecs (FFmpeg backend)
  libfftw3-dev             # spectra
  libeigen3-dev            # vectors, quaternions, least squares
  libgsl-dev               # root finding, minimisation, distributions, ODE references
  libgtest-dev libgmock-dev googletest
  libbenchmark-dev         # bench/
  libyaml-cpp-dev          # run and scene files
  nlohmann-json3-dev       # JSON output
  libcli11-dev             # command line
  gnuplot-nox              # campaign figures (PNG via the pngcairo/png terminal)
  clang                    # fuzz preset (libFuzzer)
  openmpi-bin              # `mpirun -np N wavetank sweep` (ranks from the environment, no MPI link)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

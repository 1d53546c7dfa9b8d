#!/usr/bin/env bash
# Installs Cairn's build and test dependencies from Debian 12's packages (only what is missing).
# Runs apt-get as root, or through sudo when not root.
set -euo pipefail

PACKAGES=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev           # Eigen 3.4
  libceres-dev            # Ceres 2.1 (built with SuiteSparse)
  libsuitesparse-dev      # CHOLMOD for the chordal initialisation
  libopenblas-dev         # OpenBLAS for CHOLMOD's supernodal factorisation (linked ahead of Ceres' ATLAS)
  libgfortran-12-dev      # libgfortran.a: OpenBLAS' LAPACK linked into `cairn` (cmake/CairnStaticSolverStack.cmake)
  libopencv-dev libopencv-contrib-dev   # OpenCV 4.6 with contrib (ximgproc, rgbd)
  libopengv-dev           # three-point RANSAC (threept_arun)
  libnanoflann-dev        # kd-trees: ICP, the loop closure's face signatures
  libigraph-dev           # maximum cliques: the loop closure's face-configuration consistency
  cyclonedds-dev cyclonedds-tools  # Cyclone DDS 0.10 C API and idlc (the DDS nodes)
  libsqlite3-dev          # durable graph storage of the backend service
  libcli11-dev            # argument parsing
  nlohmann-json3-dev      # JSON
  libgtest-dev libgmock-dev
  libbenchmark-dev        # Google Benchmark
  clang-format clang-tidy # scripts/lint.sh (run by CI)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "cairn: all build dependencies are installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "cairn: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
echo "cairn: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"

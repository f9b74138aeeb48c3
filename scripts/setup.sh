#!/usr/bin/env bash
# Installs the Debian 12 packages vishist needs (only those missing), then configures and builds it (Release).
# Usage: scripts/setup.sh [extra apt packages...]; BUILD_DIR overrides the build directory (default: build).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config pocl-opencl-icd ocl-icd-opencl-dev opencl-c-headers opencl-clhpp-headers
          clinfo libglm-dev libopenimageio-dev openimageio-tools zlib1g-dev nlohmann-json3-dev libcli11-dev libgtest-dev googletest
          libbenchmark-dev fonts-dejavu-core
          # NLopt: the bound-constrained L-BFGS of optimize --method gradient
          libnlopt-dev libnlopt-cxx-dev
          # test only: the exact LP (GLPK) that EMD-hat is checked against.
          libglpk-dev
          # DICOM (GDCM), VTK XML / XML TF files (pugixml), NRRD bzip2 (libbz2)
          # (Debian's GDCM CMake package checks that the gdcm tools of libgdcm-tools exist, so configure needs them.)
          libgdcm-dev libgdcm-tools libpugixml-dev libbz2-dev
          # Debian's OpenImageIO CMake target lists /usr/include/opencv4 among its include directories, so configure
          # fails without libopencv-dev; the distance bench also compares against cv::EMD with it.
          libopencv-dev
          # MPI (Open MPI): histogram, sweep and optimize split across ranks under mpirun (docs/scale-out.md)
          libopenmpi-dev openmpi-bin
          # The library layer: the Python module (pybind11 on Debian's /usr/bin/python3), its tests and pip install.
          pybind11-dev python3-dev python3-numpy python3-pytest python3-setuptools python3-pip python3-venv
          # `vishist serve` (the studio): cpp-httplib; its browser tests: Debian's Chromium and Node (playwright-core)
          libcpp-httplib-dev chromium nodejs "$@")
# npm comes with some Node packages (NodeSource's) and separately in Debian's.
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The browser tests' driver (tests/browser/package-lock.json): playwright-core only, no browser download (it drives
# /usr/bin/chromium). Reinstalled when the lock file changed.
if ! cmp -s tests/browser/package-lock.json tests/browser/node_modules/.vishist-installed-lock 2>/dev/null; then
  (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error && cp package-lock.json node_modules/.vishist-installed-lock)
fi

build_dir="${BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build_dir" -j"$(nproc)"

#!/usr/bin/env bash
# Installs what is missing, builds vishist (Release) and runs every test with CTest on the OpenCL CPU device (PoCL).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"

#!/usr/bin/env bash
# Installs what is missing, builds vishist (Release) and runs every test with CTest on the OpenCL CPU device (PoCL).
# Tests labelled `datasets` read $VISHIST_DATA (default ../shared/data) and report themselves skipped without it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
data="${VISHIST_DATA:-../shared/data}"
if [ -d "$data" ]; then
  echo "test: datasets folder $data found: the tests labelled 'datasets' run"
else
  echo "test: no datasets folder at $data (set VISHIST_DATA): the tests labelled 'datasets' are reported as skipped"
fi
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"

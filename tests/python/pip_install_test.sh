#!/usr/bin/env bash
# `pip install .` into a fresh virtual environment (Debian's numpy through --system-site-packages, no network), then
# import the installed module from outside the source tree and compute a histogram.
# Usage: pip_install_test.sh PYTHON CMAKE_BUILD_DIR WORK_DIR
set -euo pipefail
python=$1 build=$2 work=$3
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "$work"
mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
# Reuse the configured build tree so the test does not recompile the engine.
VISHIST_CMAKE_BUILD_DIR="$build" "$work/venv/bin/python" -m pip install --no-build-isolation --no-deps --no-index -q "$source_dir"
cd "$work"
"$work/venv/bin/python" - "$source_dir" <<'PY'
import os, sys
import vishist
here = os.path.dirname(vishist.__file__)
assert here.startswith(sys.prefix), ("not the installed copy", here, sys.prefix)
h = vishist.Session(os.path.join(sys.argv[1], "data", "neghip.nhdr")).histogram(views=2)
assert h.visibility.shape == (2, 32) and h.count.sum() > 0
print("installed vishist at", here, "histogram ok")
PY
rm -rf "$work"

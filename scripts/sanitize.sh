#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer (clang, the build-fuzz folder that
# scripts/fuzz.sh also uses) and runs the whole CTest suite once under them. Usage: scripts/sanitize.sh [ctest args...]
# Leak checking is off: PoCL's compiler keeps caches alive until exit; every other ASan/UBSan finding fails the test.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-fuzz
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DVISHIST_FUZZ=ON \
        -DVISHIST_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" "$@"

#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer (clang, the build-fuzz folder that
# scripts/fuzz.sh also uses) and runs the whole CTest suite once under them. Usage: scripts/sanitize.sh [ctest args...]
# Leak checking is off: PoCL's compiler keeps caches alive until exit; every other ASan/UBSan finding fails the test.
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-fuzz
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "$(basename "$0"): needs clang and libFuzzer: apt-get install clang libclang-rt-14-dev" >&2
  exit 1
fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DVISHIST_FUZZ=ON \
        -DVISHIST_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" "$@" 2>&1 | tee "$build/sanitize.log"
exit "${PIPESTATUS[0]}"

#!/usr/bin/env bash
# Builds everything with AddressSanitizer + UndefinedBehaviorSanitizer into build-asan (its own folder: the fuzz
# build of scripts/fuzz.sh is separate) and runs the whole CTest suite once under them.
# Usage: scripts/sanitize.sh [ctest args...]   SANITIZE_NO_BUILD=1 runs the tests as built; CXX picks the compiler
# (default g++: ccache-friendly; clang++ works too). The log goes to build-asan/sanitize.log.
# Runtime options, and why:
#   detect_leaks=0      PoCL and the LLVM it loads keep their compiler caches and worker threads alive until exit;
#                       LeakSanitizer reports them as leaks at exit. Every other ASan finding still fails the test.
#   halt_on_error / -fno-sanitize-recover=undefined: any UBSan finding aborts the test (so it fails), with a stack.
# The Python module is built too: python3 is not instrumented, so its CTests (python.pytest, python.pip_install) run
# with the ASan runtime LD_PRELOADed (tests/api/api_tests.cmake sets it under VISHIST_SANITIZE, g++ builds only).
# The whole suite, the tests labelled `datasets` included when ../shared/data (or $VISHIST_DATA) is there, is
#   nice -n 10 scripts/sanitize.sh
# The log records the command, the start and the wall time (scripts/reliability_report.sh quotes them).
#   (protect_shadow_gap is left at its default: PoCL's CPU device runs in-process and needs no fixed mappings.)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
cxx="${CXX:-g++}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" -DVISHIST_SANITIZE=ON -DVISHIST_BUILD_PYTHON=ON \
        -DVISHIST_BUILD_BENCH=OFF >/dev/null
fi
[ "${SANITIZE_NO_BUILD:-0}" = 1 ] || cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
echo "sanitize: ASAN_OPTIONS=$ASAN_OPTIONS UBSAN_OPTIONS=$UBSAN_OPTIONS compiler=$cxx" > "$build/sanitize.log"
echo "sanitize: command: scripts/sanitize.sh${*:+ $*}" >> "$build/sanitize.log"
echo "sanitize: started $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)" >> "$build/sanitize.log"
start=$(date +%s)
status=0
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" "$@" 2>&1 | tee -a "$build/sanitize.log" || status=$?
echo "sanitize: wall time $(( $(date +%s) - start )) s, exit $status" >> "$build/sanitize.log"
exit "$status"

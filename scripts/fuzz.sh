#!/usr/bin/env bash
# Fuzzes every reader with libFuzzer (clang, ASan + UBSan) for N seconds each, starting from tests/fuzz/corpus.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET=60] [TARGET...]   (targets: nrrd metaimage nifti nifti_gz tf histogram
#        vti vtk nifti2 tf_xml tf_1dt tf_vp)
# New inputs go to build-fuzz/corpus/<target>/ (the repository's seeds are not touched); crashes to build-fuzz/crashes/.
# Prints one line per target: "fuzz <target>: <executions> executions in <s> s, <n> corpus inputs, <k> crashes".
# FUZZ_NO_BUILD=1 runs the fuzzers as built; FUZZ_JOBS=N runs N targets at once. FUZZ_MERGE=1 merges the new inputs that add coverage back into tests/fuzz/corpus/.
set -euo pipefail
cd "$(dirname "$0")/.."
invocation="scripts/fuzz.sh $*"
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(nrrd metaimage nifti nifti_gz tf histogram vti vtk nifti2 tf_xml tf_1dt tf_vp)
build=build-fuzz
if ! command -v clang++ >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "$(basename "$0"): needs clang and libFuzzer: apt-get install clang libclang-rt-14-dev" >&2
  exit 1
fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DVISHIST_FUZZ=ON \
        -DVISHIST_BUILD_BENCH=OFF -DVISHIST_BUILD_PYTHON=OFF >/dev/null
fi
[ "${FUZZ_NO_BUILD:-0}" = 1 ] || cmake --build "$build" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")
mkdir -p "$build/crashes"
echo "$seconds" > "$build/fuzz_seconds"
# What ran, for scripts/reliability_report.sh.
echo "FUZZ_JOBS=${FUZZ_JOBS:-1} $invocation, started $(date -u '+%Y-%m-%d %H:%M UTC'), load average $(cut -d' ' -f1-3 /proc/loadavg)" > "$build/fuzz_run"
export ASAN_OPTIONS="detect_leaks=0:allocator_may_return_null=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
fuzz_one() {
  local t=$1 log status execs crashes
  mkdir -p "$build/corpus/$t"
  log="$build/fuzz_$t.log"
  status=0
  "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=20 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$build/crashes/${t}_" "$build/corpus/$t" "tests/fuzz/corpus/$t" >"$log" 2>&1 || status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  crashes=$(ls "$build/crashes" | grep -c "^${t}_" || true)
  echo "fuzz $t: ${execs:-0} executions in $seconds s, $(ls "$build/corpus/$t" | wc -l) corpus inputs, $crashes crashes (exit $status, log $log)"
  if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    "$build/tests/fuzz/fuzz_$t" -merge=1 "tests/fuzz/corpus/$t" "$build/corpus/$t" >>"$log" 2>&1
  fi
}
# FUZZ_JOBS=N fuzzes N targets at a time (each for SECONDS of wall time; default 1, one after another).
jobs="${FUZZ_JOBS:-1}"
running=0
for t in "${targets[@]}"; do
  if [ "$running" -ge "$jobs" ]; then wait -n || true; running=$((running - 1)); fi
  fuzz_one "$t" &
  running=$((running + 1))
done
wait

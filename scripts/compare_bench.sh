#!/usr/bin/env bash
# Side-by-side throughput of two bench_histogram binaries: ROUNDS interleaved runs (old, new, old, new, ...) of the
# same benchmarks, then the median items/s (or time) of each benchmark per binary and their ratio new/old.
# Usage: scripts/compare_bench.sh OLD_BENCH NEW_BENCH [FILTER] [ROUNDS]
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2")
filter=${3:-'BM_HistogramKernel/u16:0/nearest:[01]/oblique:1/bins:32/float:0|BM_Sweep/ray_spacing:2|BM_PopulationCached/ray_spacing:2|BM_SamplingOnlyKernel/nearest:0/oblique:1'}
rounds=${4:-3}
cd "$(dirname "$0")/.."
work=$(mktemp -d /tmp/vishist_bench.XXXXXX)
for r in $(seq 1 "$rounds"); do
  for which in old new; do
    "${!which}" --benchmark_filter="$filter" --benchmark_format=json > "$work/$which.$r.json" 2> /dev/null
    echo "bench: round $r $which done" >&2
  done
done
python3 - "$work" "$rounds" <<'PY'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
def load(which):
    runs = {}
    for r in range(1, rounds + 1):
        for b in json.load(open(f"{work}/{which}.{r}.json"))["benchmarks"]:
            # The bench's own throughput counter (Msamples/s or histograms/s).
            key = "Msamples/s" if "Msamples/s" in b else "histograms/s"
            runs.setdefault(b["name"] + " [" + key + "]", []).append(b[key])
    return {k: statistics.median(v) for k, v in runs.items()}
old, new = load("old"), load("new")
print(f"{'benchmark (median of the rounds)':78s} {'old':>12s} {'new':>12s} {'new/old':>8s}")
for name in old:
    if name in new:
        print(f"{name:78s} {old[name]:12.4g} {new[name]:12.4g} {new[name] / old[name]:8.3f}")
PY

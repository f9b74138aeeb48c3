#!/usr/bin/env bash
# Strong scaling of `vishist histogram` over MPI ranks (docs/scale-out.md): the same sweep with N = 1.. ranks,
# rounds interleaved, median of the rank-0 compute time (timing_ms.compute: split, compute and gather) and of the
# process wall time; with --split slabs also of the exchange (timing_ms.exchange: rank 0's wait in MPI_Exscan).
# Usage: bench/mpi_scaling.sh VOLUME VIEWS "1 2 3 4" ROUNDS [extra histogram options]
set -euo pipefail
volume=$1 views=$2 ranks=$3 rounds=$4
shift 4
bin="$(dirname "$0")/../build/vishist"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for r in $(seq "$rounds"); do
  for n in $ranks; do
    t0=$(date +%s.%N)
    mpirun --oversubscribe --bind-to none -np "$n" "$bin" histogram "$volume" --views "$views" --json "$tmp/h.json" "$@" 2>/dev/null
    t1=$(date +%s.%N)
    compute=$(python3 -c "import json,sys; t = json.load(open('$tmp/h.json'))['timing_ms']; print(t['compute'], t.get('exchange', 0))")
    echo "$n $compute $(python3 -c "print(($t1 - $t0) * 1000)")" >> "$tmp/times"
  done
done
python3 - "$tmp/times" <<'PY'
import sys, statistics
rows = [l.split() for l in open(sys.argv[1])]
ns = sorted({int(r[0]) for r in rows})
base = None
print("ranks  compute_ms(median)  exchange_ms(median)  wall_ms(median)  speed-up(compute)")
for n in ns:
    c = statistics.median(float(r[1]) for r in rows if int(r[0]) == n)
    x = statistics.median(float(r[2]) for r in rows if int(r[0]) == n)
    w = statistics.median(float(r[3]) for r in rows if int(r[0]) == n)
    base = base or c
    print(f"{n:5d}  {c:18.0f}  {x:19.0f}  {w:15.0f}  {base / c:8.2f}")
PY

#!/usr/bin/env bash
# Runs histogram, sweep and optimize on the shipped data (data/neghip) and the shared engine dataset with two vishist
# binaries and compares every output byte for byte; JSON is compared after removing the wall-clock fields
# (timing_ms, wall_seconds), which differ from run to run of the same binary.
# Usage: scripts/compare_outputs.sh OLD_VISHIST NEW_VISHIST [WORK_DIR]   (run from anywhere; exit 1 on a difference)
set -euo pipefail
old=$(realpath "$1"); new=$(realpath "$2")
cd "$(dirname "$0")/.."
work=${3:-$(mktemp -d /tmp/vishist_compare.XXXXXX)}
mkdir -p "$work"
engine=../shared/data/engine/engine.nhdr
neghip=data/neghip.nhdr
tf=data/neghip.tf.json

run_all() {  # binary, output dir
  local v=$1 o=$2
  "$v" histogram "$neghip" --tf "$tf" --views 72 --json "$o/neghip_hist.json" --csv "$o/neghip_hist.csv"
  "$v" histogram "$neghip" --tf "$tf" --views 6 --interpolation nearest --bins 64 --json "$o/neghip_nearest.json"
  "$v" histogram "$neghip" --views 4 --ert 0.05 --precision float --json "$o/neghip_float_ert.json"
  "$v" histogram "$engine" --views 8 --pitch 20 --json "$o/engine_hist.json"
  "$v" sweep "$neghip" --tf "$tf" --views 72 -o "$o/neghip_sweep.png" --json "$o/neghip_sweep.json"
  "$v" sweep "$engine" --views 12 --figure-size 400 -o "$o/engine_sweep.png" --json "$o/engine_sweep.json"
  "$v" render "$neghip" --tf "$tf" --yaw 30 --pitch 20 -o "$o/neghip_render.png"
  "$v" render "$engine" --yaw 10 --shading --size 200 160 -o "$o/engine_render.png"
  "$v" optimize "$neghip" --tf "$tf" --method ga --interval 0.3 0.6 --scale 2 --population 16 --excluded 4 --generations 4 \
    -o "$o/neghip_ga_tf.json" --report "$o/neghip_ga_report.json" --histograms "$o/neghip_ga"
  "$v" optimize "$neghip" --method heuristic --interval 0.4 0.7 --scale 1.5 --yaw 30 \
    -o "$o/neghip_heur_tf.json" --report "$o/neghip_heur_report.json"
  "$v" optimize "$engine" --method ga --interval 0.5 0.8 --add 0.01 --population 8 --excluded 2 --generations 2 --metric l1 \
    --step 2 --ray-spacing 2 -o "$o/engine_ga_tf.json" --report "$o/engine_ga_report.json"
}

# Both binaries write to the same path ($work/run, then moved), so file names recorded in the outputs agree.
for which in old new; do
  echo "compare: $which = ${!which}" >&2
  rm -rf "$work/run" "$work/$which"
  mkdir -p "$work/run"
  run_all "${!which}" "$work/run" 2> "$work/$which.log"
  mv "$work/run" "$work/$which"
done

status=0
for f in "$work"/old/*; do
  name=$(basename "$f")
  g="$work/new/$name"
  if [ ! -f "$g" ]; then echo "MISSING $name"; status=1; continue; fi
  case "$name" in
    *.json)
      python3 - "$f" "$g" <<'PY' || status=1
import json, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in ("timing_ms", "wall_seconds")}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
a, b = (strip(json.load(open(p))) for p in sys.argv[1:3])
# Compare the re-serialised text (number formatting included), not just equal values.
same = json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
print(("same      " if same else "DIFFERENT ") + sys.argv[1].rsplit("/", 1)[1])
sys.exit(0 if same else 1)
PY
      ;;
    *)
      if cmp -s "$f" "$g"; then echo "same      $name (bytes)"; else echo "DIFFERENT $name (bytes)"; status=1; fi
      ;;
  esac
done
# Byte identity of the JSON text itself, with only the wall-clock lines cut out (the "timing_ms" object and the
# "wall_seconds" line of reports).
clock_free() { awk '/"timing_ms": \{/ {skip = 1} !skip && !/"wall_seconds":/ {print} skip && /^ *\},?$/ {skip = 0}' "$1"; }
for f in "$work"/old/*.json; do
  name=$(basename "$f")
  if cmp -s <(clock_free "$f") <(clock_free "$work/new/$name"); then echo "bytes     $name"
  else echo "DIFFERENT BYTES $name"; status=1; fi
done
echo "compare: outputs in $work" >&2
exit $status

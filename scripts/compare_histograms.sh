#!/usr/bin/env bash
# Histogram outputs of two vishist builds compared byte for byte, over the engine's paths: packet and scalar kernels,
# the adaptive march, depth slabs (one pass and the two-pass split), early ray termination, float accumulation,
# nearest sampling, other steps and ray spacings, a value range, a sweep, and Python's run-cache re-evaluations.
# JSON is compared with the wall-clock "timing_ms" object cut out and, with --ignore-plan, the "plan" object under
# "settings" (which records the path that ran); CSV and PNG byte for byte.
# Usage: scripts/compare_histograms.sh [--ignore-plan] OLD_BUILD_DIR NEW_BUILD_DIR [WORK_DIR]
#   (build dirs holding vishist and python/vishist; exit 1 on a difference)
set -euo pipefail
ignore_plan=0
if [ "${1:-}" = "--ignore-plan" ]; then ignore_plan=1; shift; fi
old=$(realpath "$1"); new=$(realpath "$2")
cd "$(dirname "$0")/.."
work=${3:-$(mktemp -d /tmp/vishist_histograms.XXXXXX)}
mkdir -p "$work"
engine=../shared/data/engine/engine.nhdr
[ -f "$engine" ] || engine=data/engine_crop.nhdr
neghip=data/neghip.nhdr
tf=data/neghip.tf.json
python=${PYTHON:-$(command -v /usr/bin/python3 || command -v python3)}  # the interpreter the module was built for

run_all() {  # build dir, output dir
  local v=$1/vishist o=$2
  "$v" histogram "$neghip" --tf "$tf" --views 12 --json "$o/packet.json" --csv "$o/packet.csv"
  VISHIST_KERNEL_CONFIG=gpu "$v" histogram "$neghip" --tf "$tf" --views 4 --json "$o/scalar.json"
  "$v" histogram "$engine" --views 4 --pitch 20 --march adaptive --json "$o/adaptive.json"
  "$v" histogram "$engine" --views 3 --slabs 3 --json "$o/slabs.json" --csv "$o/slabs.csv"
  "$v" histogram "$engine" --views 2 --slabs 3 --split slabs --json "$o/slab_split.json"
  "$v" histogram "$engine" --views 2 --slabs 2 --march adaptive --precision float --json "$o/slabs_adaptive_float.json"
  "$v" histogram "$neghip" --tf "$tf" --views 4 --ert 0.05 --json "$o/ert.json"
  "$v" histogram "$neghip" --views 4 --ert 0.05 --precision float --json "$o/float_ert.json"
  "$v" histogram "$neghip" --tf "$tf" --views 6 --interpolation nearest --bins 64 --json "$o/nearest.json"
  "$v" histogram "$engine" --views 3 --interpolation nearest --march adaptive --json "$o/nearest_adaptive.json"
  "$v" histogram "$neghip" --tf "$tf" --views 6 --step 0.5 --ray-spacing 2 --json "$o/steps.json"
  "$v" histogram "$neghip" --tf "$tf" --yaw 33 --pitch -20 --range 20 200 --tf-entries 64 --bins 16 --json "$o/range.json"
  "$v" sweep "$neghip" --tf "$tf" --views 24 --figure-size 400 -o "$o/sweep.png" --json "$o/sweep.json"
  PYTHONPATH=$1/python "$python" - "$neghip" "$tf" "$o" <<'PY'
# Run-cache re-evaluations: many TFs at a view, and a sweep through the per-view caches (visibility as exact text).
import json, sys
import vishist
volume, tf, out = sys.argv[1:4]
session = vishist.Session(volume)
tfs = [{"opacity": [[0, 0], [c, 0], [min(1.0, c + 0.2), a], [1, a]]} for c, a in ((0.2, 0.5), (0.4, 0.9), (0.6, 0.3))]
rows = session.histograms(tfs, view=(30, 10), run_cache=True)
with open(out + "/python_run_cache_many.json", "w") as f:
    json.dump({"visibility": rows.tolist()}, f)
for i, t in enumerate(tfs):
    result = session.histogram(t, views=6, pitch=15, run_cache=True)
    with open(out + "/python_run_cache_%d.json" % i, "w") as f:
        f.write(result.to_json())
PY
}

# Both builds write to the same path ($work/run, then moved), so file names recorded in the outputs agree.
for which in old new; do
  echo "compare: $which = ${!which}" >&2
  rm -rf "$work/run" "$work/$which"
  mkdir -p "$work/run"
  run_all "${!which}" "$work/run" 2> "$work/$which.log"
  mv "$work/run" "$work/$which"
done

# The JSON text without the clock (and the plan): "timing_ms" and "plan" are objects printed one key a line.
cut_out() {
  awk -v plan="$ignore_plan" '
    !skip && (/"timing_ms": \{/ || (plan && /"plan": \{/)) { skip = 1; depth = 0 }
    skip { depth += gsub(/\{/, "{"); depth -= gsub(/\}/, "}"); if (depth == 0) skip = 0; next }
    { print }' "$1" | sed -e 's/,$//'
}
status=0
for f in "$work"/old/*; do
  name=$(basename "$f")
  g="$work/new/$name"
  if [ ! -f "$g" ]; then echo "MISSING   $name"; status=1; continue; fi
  case "$name" in
    *.json) if cmp -s <(cut_out "$f") <(cut_out "$g"); then echo "same      $name"; else echo "DIFFERENT $name"; status=1; fi ;;
    *) if cmp -s "$f" "$g"; then echo "same      $name (bytes)"; else echo "DIFFERENT $name (bytes)"; status=1; fi ;;
  esac
done
echo "compare: outputs in $work" >&2
exit $status

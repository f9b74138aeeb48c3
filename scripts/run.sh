#!/usr/bin/env bash
# The main job: installs what is missing, builds vishist, and computes a 72-view visibility-histogram sweep of the
# shipped neghip dataset with its default TF, writing JSON, CSV and pictures to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
vishist=build/vishist
out=out
mkdir -p "$out"
tf=data/neghip.tf.json
[ -f "$tf" ] || tf=""
tf_args=()
[ -n "$tf" ] && tf_args=(--tf "$tf")
"$vishist" devices
"$vishist" histogram data/neghip.nhdr "${tf_args[@]}" --views 72 --json "$out/neghip_histograms.json" --csv "$out/neghip_histograms.csv"
if "$vishist" sweep --help >/dev/null 2>&1 && [ -n "$tf" ]; then
  "$vishist" sweep data/neghip.nhdr --tf "$tf" --views 72 -o "$out/neghip_sweep.png" --json "$out/neghip_sweep.json"
  "$vishist" render data/neghip.nhdr --tf "$tf" --yaw 30 --pitch 20 -o "$out/neghip_render.png"
fi
echo
echo "Results are in $(pwd)/$out:"
ls -1 "$out" | sed 's/^/  /'

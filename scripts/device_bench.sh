#!/usr/bin/env bash
# Builds Release and runs the throughput, run-cache and gradient benchmarks on every OpenCL device present (PoCL's
# CPU device, GPUs), writing one table, markdown and CSV, with each device named (docs/performance.md, "Every
# device"). Medians of repetitions; the plain C loop cref.c (CPU, all cores) once beside them.
#
# Usage: scripts/device_bench.sh [--quick] [--out DIR] [--build DIR] [--prebuilt DIR | --bundle DIR]
#   --quick         one repetition of the smallest cases: a check that everything runs
#   --out DIR       the table (device_bench.md, device_bench.csv) and the raw results (default build-device-bench/results)
#   --build DIR     the Release build directory (default build-device-bench)
#   --bundle DIR    build, then copy the programs and the shared libraries they load into DIR, and stop: for a
#                   machine that has an OpenCL driver but not the build dependencies (scripts/setup.sh)
#   --prebuilt DIR  run the programs of such a bundle instead of building
# Environment: VISHIST_BENCH_VOLUME, the engine volume (default ../shared/data/engine/engine.nhdr, else the shipped
# data/engine_crop.nhdr); DEVICE_BENCH_REPETITIONS (default 3, --quick 1).
set -uo pipefail
cd "$(dirname "$0")/.."
quick=0 out=build-device-bench/results build=build-device-bench prebuilt="" bundle=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --out) out=$2; shift ;;
    --build) build=$2; shift ;;
    --prebuilt) prebuilt=$2; shift ;;
    --bundle) bundle=$2; shift ;;
    -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "device_bench: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
fail() { echo "device_bench: $*" >&2; exit 1; }
started=$(date +%s)
python=$(command -v python3) || fail "python3 is needed to write the table"

# --- the programs -----------------------------------------------------------------------------------------------
programs=(vishist bench_cref bench_histogram bench_gradient)
if [ -n "$prebuilt" ]; then
  bin=$(realpath "$prebuilt") || fail "no bundle at $prebuilt"
  for p in "${programs[@]}"; do [ -x "$bin/$p" ] || fail "$bin/$p is missing (make the bundle with --bundle)"; done
  export LD_LIBRARY_PATH="$bin/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
else
  command -v cmake > /dev/null || fail "cmake is missing: install the build dependencies (scripts/setup.sh) or run a bundle (--prebuilt)"
  launcher=()
  command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  echo "device_bench: building Release in $build" >&2
  mkdir -p "$build"
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DVISHIST_BUILD_TESTS=OFF -DVISHIST_BUILD_PYTHON=OFF \
    -DVISHIST_BUILD_BENCH=ON -DVISHIST_MPI=OFF "${launcher[@]}" > "$build/configure.log" 2>&1 ||
    fail "configuring failed (build dependencies missing? scripts/setup.sh installs them; a machine without them can run a bundle, --prebuilt): $build/configure.log"
  cmake --build "$build" -j "$(nproc)" --target "${programs[@]}" > "$build/build.log" 2>&1 ||
    fail "the build failed: $build/build.log"
  bin=$(realpath "$build")
  for p in bench_cref bench_histogram bench_gradient; do ln -sf "bench/$p" "$bin/$p"; done
  if [ -n "$bundle" ]; then
    mkdir -p "$bundle/lib"
    for p in "${programs[@]}"; do cp -L "$bin/$p" "$bundle/"; done
    # Every shared library the programs load but the C library's own (the target's glibc loads those).
    for p in "${programs[@]}"; do ldd "$bin/$p"; done | awk '$3 ~ /^\// {print $3}' | sort -u |
      grep -Ev '/(libc|libm|libdl|libpthread|librt|ld-linux[^/]*)\.so' | xargs -r cp -L -t "$bundle/lib/"
    echo "device_bench: bundle in $bundle ($(du -sh "$bundle" | cut -f1)); run: scripts/device_bench.sh --prebuilt $bundle" >&2
    exit 0
  fi
fi

built=$(date +%s)

# --- the devices and the scene ----------------------------------------------------------------------------------
volume=${VISHIST_BENCH_VOLUME:-../shared/data/engine/engine.nhdr}
[ -f "$volume" ] || volume=data/engine_crop.nhdr
export VISHIST_BENCH_VOLUME=$(realpath "$volume")
devices=$("$bin/vishist" devices) || fail "no OpenCL device found (vishist devices)"
reps=${DEVICE_BENCH_REPETITIONS:-$([ $quick = 1 ] && echo 1 || echo 3)}
mkdir -p "$out/raw"
rm -f "$out"/raw/*.json "$out"/raw/*.log
if [ $quick = 1 ]; then
  histogram_cases='BM_HistogramKernel/u16:0/nearest:0/oblique:1/bins:256/float:0/|BM_OneTfCached/single:1/'
  cref_views='1' cref_nearest='0'
else
  histogram_cases='BM_HistogramKernel/u16:0/nearest:[01]/oblique:[01]/bins:256/float:0/|BM_Sweep/ray_spacing:2/'
  histogram_cases+='|BM_PopulationCached/ray_spacing:2/|BM_OneTfCached/single:1/'
  cref_views='[01]' cref_nearest='[01]'
fi

# One program on one device: Google Benchmark's JSON (medians of the repetitions) into raw/, its log beside it.
run_bench() {  # tag, device filter, program, filter regex
  local tag=$1 device=$2 program=$3 filter=$4
  echo "device_bench: $tag: $program" >&2
  VISHIST_DEVICE=$device "$bin/$program" --benchmark_filter="$filter" --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true --benchmark_out="$out/raw/${tag}_$program.json" \
    --benchmark_out_format=json > "$out/raw/${tag}_$program.log" 2>&1 ||
    echo "device_bench: $tag: $program failed (see $out/raw/${tag}_$program.log)" >&2
}

index=0
echo "$devices" > "$out/raw/devices.txt"
while IFS= read -r line; do
  # "N: PLATFORM: NAME [TYPE, ...] VERSION": the device is "PLATFORM: NAME", as --device and VISHIST_DEVICE match it.
  device=$(sed -E 's/^[0-9]+: (.*) \[.*$/\1/' <<< "$line")
  type=$(sed -E 's/^[^[]*\[([A-Z]+),.*$/\1/' <<< "$line")
  tag=device$index
  echo "$device|$type" > "$out/raw/$tag.name"
  run_bench "$tag" "$device" bench_histogram "$histogram_cases"
  # The packet kernel (variant 1) is the CPU devices' march; a GPU runs visibility.cl (variant 0).
  variants=$([ "$type" = CPU ] && echo '[01]' || echo '0')
  run_bench "$tag" "$device" bench_cref "BM_Kernel/variant:$variants/u16:0/nearest:$cref_nearest/view:$cref_views/"
  run_bench "$tag" "$device" bench_gradient 'BM_Interleaved/ray_spacing:2/'
  index=$((index + 1))
done <<< "$devices"
# cref.c on the host's cores, once (no OpenCL device involved).
run_bench host "" bench_cref "BM_Cref/u16:0/nearest:$cref_nearest/view:$cref_views/"

# --- the table ----------------------------------------------------------------------------------------------------
seconds=$(( $(date +%s) - started )) build_seconds=$(( built - started ))
"$python" - "$out" "$reps" "$seconds" "$build_seconds" "$VISHIST_BENCH_VOLUME" <<'PY'
import csv, glob, json, os, platform, subprocess, sys
out, reps, seconds, build_seconds, volume = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]

def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.machine()

def command(args):
    try:
        return subprocess.run(args, capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""

# What each benchmark's row shows: (name prefix, case text, counter, unit).
METRICS = [
    ("BM_HistogramKernel", "full march, 256 bins", "Msamples/s", "M samples/s"),
    ("BM_Sweep", "72-view sweep, ray spacing 2", "histograms/s", "histograms/s"),
    ("BM_PopulationCached", "run cache: 60 TFs at one view, ray spacing 2", "histograms/s", "histograms/s"),
    ("BM_OneTfCached", "run cache: one new TF at one view", "histograms/s", "histograms/s"),
    ("BM_Kernel", "cref.c's scene (256^3, 256^2 rays x 256 samples)", "Msamples/s", "M samples/s"),
    ("BM_Cref", "cref.c itself (plain C, OpenMP, host cores)", "Msamples/s", "M samples/s"),
    ("BM_Interleaved", "gradient: (forward + adjoint) / cached evaluation", "value_gradient_x", "x"),
]

def case_of(name):
    parts = {}
    for p in name.split("/")[1:]:
        if ":" in p:
            k, v = p.split(":", 1)
            parts[k] = v
    words = []
    if "variant" in parts:
        words.append({"0": "visibility.cl", "1": "packet kernel"}.get(parts["variant"], "variant " + parts["variant"]))
    if "nearest" in parts:
        words.append("nearest" if parts["nearest"] == "1" else "trilinear")
    if "oblique" in parts:
        words.append("oblique" if parts["oblique"] == "1" else "axis")
    if "view" in parts:
        words.append({"0": "axis", "1": "oblique"}.get(parts["view"], "view " + parts["view"]))
    return ", ".join(words)

rows, values = [], {}
tags = sorted(os.path.basename(p)[:-5] for p in glob.glob(os.path.join(out, "raw", "*.name")))
for tag in tags + ["host"]:
    if tag == "host":
        device, kind = "host: %s, %d cores" % (cpu_model(), os.cpu_count()), "CPU"
    else:
        device, kind = open(os.path.join(out, "raw", tag + ".name")).read().strip().split("|")
    order = ["bench_histogram", "bench_cref", "bench_gradient"]
    paths = glob.glob(os.path.join(out, "raw", tag + "_*.json"))
    for path in sorted(paths, key=lambda p: [o in p for o in order].index(True) if any(o in p for o in order) else 9):
        try:
            doc = json.load(open(path))
        except (OSError, ValueError):
            rows.append((device, kind, os.path.basename(path), "no result", "", ""))
            continue
        for b in doc.get("benchmarks", []):
            if b.get("aggregate_name", "median") != "median" and reps > 1:
                continue
            name = b.get("run_name", b["name"])
            for prefix, what, counter, unit in METRICS:
                if name.startswith(prefix + "/"):
                    value = b.get(counter)
                    text = "error: " + b.get("error_message", "") if b.get("error_occurred") else (
                        "%.4g" % value if value is not None else "n/a")
                    case = case_of(name)
                    row = (device, kind, what + (" — " + case if case else ""), text, unit, name)
                    # A case registered twice (interleaved against drifting load) shows the median of its runs.
                    same = [i for i, r in enumerate(rows) if r[0] == device and r[5] == name]
                    if not same:
                        rows.append(row)
                        values[(device, name)] = [value] if value is not None else []
                    elif value is not None:
                        values[(device, name)].append(value)
                        runs = sorted(values[(device, name)])
                        rows[same[0]] = row[:3] + ("%.4g" % runs[(len(runs) - 1) // 2],) + row[4:]
    logs = [p for p in glob.glob(os.path.join(out, "raw", tag + "_*.log"))
            if not os.path.exists(p[:-4] + ".json") or os.path.getsize(p[:-4] + ".json") == 0]
    for p in logs:
        rows.append((device, kind, os.path.basename(p)[len(tag) + 1:-4] + " failed", "see raw/" + os.path.basename(p), "", ""))

commit = command(["git", "rev-parse", "--short", "HEAD"]) or "unknown"
load = command(["uptime"])
header = ["device", "type", "benchmark", "median", "unit", "benchmark name"]
with open(os.path.join(out, "device_bench.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(header)
    w.writerows(rows)
with open(os.path.join(out, "device_bench.md"), "w") as f:
    f.write("# Benchmarks on every OpenCL device\n\n")
    f.write("`scripts/device_bench.sh` at commit %s: medians of %d repetition(s), volume %s; %d s in all, %d s of "
            "them building. Host: %s, %d cores; load: %s.\n\n" % (commit, reps, os.path.basename(volume), seconds,
                                                                  build_seconds, cpu_model(), os.cpu_count(), load))
    f.write("| " + " | ".join(header[:5]) + " |\n|" + "---|" * 5 + "\n")
    for r in rows:
        f.write("| " + " | ".join(r[:5]) + " |\n")
print(open(os.path.join(out, "device_bench.md")).read())
PY
echo "device_bench: wrote $out/device_bench.md and $out/device_bench.csv in $seconds s" >&2

#!/usr/bin/env bash
# Regenerates docs/reliability.md from measurements: peak memory of volume reads (/usr/bin/time -v), the fuzz
# corpus replay, the hostile-input and fault tests, and (when scripts/fuzz.sh and scripts/sanitize.sh have run)
# the fuzzers' execution counts and the sanitizer run. Usage: scripts/reliability_report.sh [TILES=350]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${BUILD_DIR:-build}"
tiles="${1:-350}"
cmake --build "$build" -j"$(nproc)" --target read_volume_probe fuzz_corpus_replay test_core test_io test_cli test_render vishist >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
machine="$(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, $(free -g | awk '/Mem:/{print $2}') GiB"

# 1. Peak resident memory of reading each volume (the volume's bytes from the probe's own report).
volume_bytes=$(python3 tests/tools/make_big_volumes.py "$tmp" "$tiles")
memory_rows=""
for f in big_gzip.nhdr big.nii.gz big_scaled.nii.gz big_raw.nhdr; do
  /usr/bin/time -v "$build/tests/read_volume_probe" "$tmp/$f" >"$tmp/probe.out" 2>"$tmp/time.txt"
  bytes=$(sed -n 's/.*, \([0-9]*\) bytes,.*/\1/p' "$tmp/probe.out")
  kib=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$tmp/time.txt")
  ratio=$(python3 -c "print(f'{$kib*1024/$bytes:.3f}')")
  memory_rows+="| \`$f\` | $(cat "$tmp/probe.out" | cut -d, -f1) | $bytes | $((kib * 1024)) | **${ratio}×** |"$'\n'
done

# 2. The fuzz corpus replayed through the fuzz entry points (normal build).
replay=$("$build/tests/fuzz/fuzz_corpus_replay" tests/fuzz/corpus | sed 's/^/    /')

# 3. Hostile inputs and faults: the gtest suites that hold them, run now.
run_suite() {  # binary filter -> "passed/total"
  local out
  out=$("$build/tests/$1" --gtest_filter="$2" --gtest_brief=1 2>&1 || true)
  local total passed
  total=$("$build/tests/$1" --gtest_filter="$2" --gtest_list_tests | grep -c '^  ' || true)
  passed=$(echo "$out" | sed -n 's/.*\[  PASSED  \] \([0-9]*\) test.*/\1/p')
  echo "${passed:-0}/$total"
}
keys=$(run_suite test_core 'Files/NumberKey.*')
reader_errors=$(run_suite test_io 'ReaderErrors.*')
mutations=$(run_suite test_io 'ReaderRobustness.*')
outputs=$(run_suite test_core 'OutputFile.*')
faults=$(run_suite test_cli 'ReliabilityCli.*')
interrupts=$(run_suite test_cli 'InterruptCli.*')
limits=$(run_suite test_render 'DeviceLimits.*')
ties=$(run_suite test_render 'ExactTies.*')
tie_lines=$("$build/tests/test_render" --gtest_filter='ExactTies.Disagreements*' 2>&1 | sed -n 's/^\[ ties     \] /    /p')

# 4. Fuzzing and sanitizers, from the logs of scripts/fuzz.sh and scripts/sanitize.sh (build-fuzz/).
fuzz_rows=""
for t in nrrd metaimage nifti nifti_gz tf histogram vti vtk nifti2 tf_xml tf_1dt tf_vp; do
  log="build-fuzz/fuzz_$t.log"
  if [ -f "$log" ]; then
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo "?")
    crashes=$(ls build-fuzz/crashes 2>/dev/null | grep -c "^${t}_" || true)
    corpus=$(ls "build-fuzz/corpus/$t" 2>/dev/null | wc -l)
    secs=$(grep -ao 'Done [0-9]* runs in [0-9]* second' "$log" | tail -1 | awk '{print $5}')
    fuzz_rows+="| $t | ${secs:-?} | ${execs} | ${corpus} | ${crashes} |"$'\n'
  else
    fuzz_rows+="| $t | | not run here (scripts/fuzz.sh) | | |"$'\n'
  fi
done
fuzz_run=$(cat build-fuzz/fuzz_run 2>/dev/null || true)
if [ -f build-asan/sanitize.log ]; then
  sanitize_options=$(sed -n '1s/^sanitize: //p' build-asan/sanitize.log)
  sanitize=$(grep -E "tests passed|tests failed" build-asan/sanitize.log | tail -1)
  sanitize_failed=$(sed -n '/The following tests FAILED/,$p' build-asan/sanitize.log | grep -E '^\s+[0-9]+ - ' | sed 's/^\s*/    /' || true)
  sanitize_date=$(date -u -r build-asan/sanitize.log +%Y-%m-%d)
  sanitize_command=$(sed -n 's/^sanitize: command: //p' build-asan/sanitize.log)
  sanitize_started=$(sed -n 's/^sanitize: started //p' build-asan/sanitize.log)
  sanitize_wall=$(sed -n 's/^sanitize: wall time //p' build-asan/sanitize.log)
  sanitize_total=$(grep -o 'Total Test time (real) = *[0-9.]* sec' build-asan/sanitize.log | tail -1 | grep -o '[0-9.]* sec')
  sanitize_labels=$(sed -n '/^Label Time Summary/,/^$/p' build-asan/sanitize.log | grep -E '^\s*\S+\s*=' | sed 's/^\s*/    /' || true)
  sanitize_python=$(grep -E 'Test +#[0-9]+: python\.' build-asan/sanitize.log | sed -E 's/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: //; s/ \.+ */: /; s/^/    /' || true)
else
  sanitize_options="the script sets ASAN_OPTIONS=detect_leaks=0, UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
  sanitize="not run here (scripts/sanitize.sh writes build-asan/sanitize.log)"
  sanitize_failed=""
  sanitize_date="-"
  sanitize_command="" sanitize_started="" sanitize_wall="" sanitize_total="" sanitize_labels="" sanitize_python=""
fi

# What these tests and campaigns found and what was fixed (kept here so the report stays generated).
findings=$(cat <<'FOUND'
## Found by these tests

- `src/render/kernel_view.cpp` (found by `ExactTies`): the kernels ran with float-precision ray positions (about
  1e-6 voxel) because every `lo` half of the hi/lo split was 0, so samples up to ~1.5e-6 voxel from a
  nearest-neighbour tie took the other voxel (the issue's 4.7e-7 and 9.4e-7). Cause, read in the assembly of the
  real translation unit (`g++ -O3 -S` with the project's flags): GCC 12.2's SLP vectorizer packs axes 0 and 1 of
  the split into one vector(2) double, and a later fold rewrites the vector round trip `(vector double)(vector
  float)v` to `v`, so `lo = v - v` (`cvtpd2ps` for hi, then `subpd %xmm0,%xmm0`); the scalar axis 2 keeps
  `cvtsd2ss`/`cvtss2sd` and was right. Not excess precision or FP contraction (`-ffp-contract=off` changes
  nothing); `-O2`, `-fno-tree-slp-vectorize` and clang 14 are right. A four-line reproducer (two axes,
  `__restrict`) shows it outside the project, which is why a one-axis test "did not reproduce". Fixed with a
  volatile load that keeps the halves from being vectorized together (the comment gives the reason);
  `KernelView.LoHalfIsTheRoundingError` checks the split directly and `ExactTies` finds no disagreement.
- `src/io/nrrd_reader.cpp` (found by the files `unu` wrote, tests/data/tools): teem writes the centring of
  `axis mins`/`axis maxs` files as `centerings:`, the reader looked only for the format page's `centers:`, so node
  axes got (max - min)/N instead of (max - min)/(N - 1) (1 instead of teem's 1.5). Both spellings are read now.
- `tests/fuzz/CMakeLists.txt`: the fuzz readers library did not link GDCM, pugixml and libbz2 since the DICOM, VTK
  and bzip2 readers joined `src/io`, so `scripts/fuzz.sh` could not build. Linked; six harnesses were added for
  the newer readers (vti, vtk, nifti2, tf_xml, tf_1dt, tf_vp), seeded from tests/data. clang 14 (the fuzz build)
  also refused a lambda capturing a structured binding in `src/tf/tf_export.cpp` (C++20 allows it from clang 16):
  rewritten with plain variables.
- 2026-12-15, `scripts/fuzz.sh 30` over the 12 targets (about 330 000 executions at load 3-4) found two UBSan
  reports: a negative count in a .1dt file (-4) and in a .vp line (-302486) was cast to size_t before it was checked
  (the .mrml reader had the same code). Fixed: one `counted_numbers` (src/tf/tf_import.cpp) compares the count as a
  double and casts through `checked_integer`; both inputs are in the seed corpus and in
  `TfImport.RefusedFilesGiveClearErrors`. Read beside it: DICOM per-slice rescaled values are now held as integers
  only within +-2^53 (the cast was undefined past int64). The table below is the campaign after the fixes, which
  shared the machine with the sanitizer run at the lowest priority.
FOUND
)
cat > docs/reliability.md <<EOF
# Reliability: what vishist promises and the figures behind it

Generated by \`scripts/reliability_report.sh\` on $(date -u +%Y-%m-%d) ($machine; PoCL CPU device). Rerun it after
changing a reader, a writer or the kernels' sampling.

## Promises

- **No crash, no undefined behaviour on any input file.** Every reader rejects what it cannot read with one line
  \`vishist: error: <file>: <problem>\` and exit status 1. Every number read from a file is checked for type,
  integrality and range before use (\`src/core/checked_number.hpp\`: \`checked_integer\`, \`checked_double\`; no float to
  integer cast of a file's number happens anywhere else), and the error names the file, the key and the bound, e.g.
  \`h.json: "settings.bins" is 10000000000, must be a whole number in [1, 65536]\`.
- **No partial output.** A regular output file is written to a temporary file beside its target and renamed over it
  only when complete and flushed (\`fsync\`): a full disk, a file-size limit, an unwritable folder or Ctrl-C leaves
  the old file (or none) and no temporary file. An output path that cannot be written (a missing folder, a
  folder) is refused before the work starts. Ctrl-C (SIGINT) or SIGTERM prints
  \`vishist: error: interrupted (SIGINT); unfinished outputs were not written\` and exits with 130 (143).
- **Outputs go where the user points.** A symlink is followed (the link stays, its target is replaced, the
  temporary file is made in the target's folder); a FIFO, a character device or a socket is opened and written in
  place, never replaced; \`-\` is standard output.
- **Device limits are checked before upload.** A volume larger than the device's largest allocation
  (\`CL_DEVICE_MAX_MEM_ALLOC_SIZE\`), or buffers larger than its global memory, are refused with the sizes and what to
  do. \`VISHIST_DEVICE_MEMORY_LIMIT=64M\` (bytes, or K/M/G) caps both limits, to test them on a large device or to
  keep vishist within a budget. An OpenCL failure mid-run names the call or kernel, the CL error and the device.
- **Bounded memory.** Compressed volumes (gzip NRRD, MetaImage, NIfTI .nii.gz) are inflated from a 1 MiB input
  buffer straight into the volume's buffer; NIfTI scaling works in place.
- **Determinism.** Histograms are bitwise identical across runs, work-group sizes and tilings (integer atomics,
  docs/semantics.md); nearest-sampling counts equal the CPU reference exactly (the rounding rule of
  docs/semantics.md, "Exact rounding"). Seeded searches repeat exactly.

## Progress and Ctrl-C

\`histogram\` (one view or \`--views\`), \`sweep\`, \`render\` and \`optimize\` report progress on stderr:

\`\`\`
vishist: histogram: 37% (26/72 views), 1 min 04 s left
vishist: histogram: 100% (72/72 views) in 1 min 42 s
\`\`\`

- **When.** On a terminal the line is rewritten in place (and nothing is drawn for work shorter than a quarter of a
  second); \`--progress\` writes it also into a file or pipe, one line per update (at most four a second, the last
  always); \`--no-progress\` never draws it. Off a terminal without \`--progress\` nothing is written, so scripted
  outputs are unchanged. \`optimize\` counts histogram evaluations of its budget; \`render\` and the centre image of
  \`sweep\` count image rows; \`histogram\` and \`sweep\` count views, and the percentage moves within a view.
- **Why it is real.** Launches are split into chunks of about 2^25 samples (rays x samples per ray;
  \`KernelConfig::chunk_samples\`, \`src/cl/kernel_config.hpp\`, about 0.3 s of trilinear marching here): whole views
  while a view is smaller than that, else rows of one view (whole rows of work-groups). The chunks are launches with
  a global offset over the same buffers, every ray is marched by exactly one chunk and the sums are integer atomics,
  so the histograms and images are **bitwise** those of one launch (\`ChunkedLaunch.*\`, tests/render: every shipped
  volume, trilinear and nearest, double and float, ERT on and off, CPU and GPU configurations, per-view TFs).
  The time left is the elapsed time (from the first chunk, after reading and compiling) times the share not done.
- **Ctrl-C** stops at once, whichever chunk is running: one thread of its own takes SIGINT and SIGTERM (blocked in
  every other thread, so the OpenCL compiler's own handlers, which LLVM installs at the first kernel build, never
  see them, and a second Ctrl-C cannot kill the process half-way; \`Interrupt.*\`, tests/core); it removes the
  temporary output file, ends an open progress line,
  prints \`vishist: error: interrupted (SIGINT); unfinished outputs were not written\` and exits
  with 130; no output file is written (\`InterruptCli.*\`, tests/cli: SIGINT sent once the first progress line of
  \`histogram --views\`, \`render\` and \`optimize\` has appeared; \`ReliabilityCli.CtrlCDuringASweepLeavesNoOutput\`).
- The library API (\`Session::histogram\`, \`Session::optimize\`) reports through its \`ProgressFn\` (return false to
  cancel); engines take a \`ProgressSink\` (\`src/core/progress.hpp\`), which the CLI's reporter implements.

## Peak memory of a volume read

\`read_volume_probe\` (tests/tools) reads one volume; \`/usr/bin/time -v\` reports its maximum resident set. The
volumes are data/headsq_quarter tiled $tiles times along z (\`tests/tools/make_big_volumes.py\`).

| file | volume | volume bytes | peak resident bytes | peak / volume |
|---|---|---|---|---|
$memory_rows
Before this work (commit bdc57df, the same probe and an int16 CT of 266600448 bytes) a gzip NRRD peaked at
403771392 bytes (1.51×), a .nii.gz at 403357696 (1.51×) and a scaled .nii.gz (float32, 533200896 bytes) at
936538112 (1.76×): the whole compressed file was held beside the volume, and scaling used a second buffer.

## Peak memory of \`histogram\` on a CPU device

On a CPU device (or any whose memory is host memory, \`CL_DEVICE_HOST_UNIFIED_MEMORY\`) the device volume is created
with \`CL_MEM_USE_HOST_PTR\` over the Volume's own bytes (\`render/device_volume.cpp\`), so there is no device copy.
PoCL uses a host pointer in place only when it is aligned to \`CL_DEVICE_MEM_BASE_ADDR_ALIGN\` (128 bytes here);
malloc's large blocks sit 16 bytes past a page, so readers fill page-aligned \`VoxelBytes\` (\`core/voxel_buffer.hpp\`)
and a misaligned buffer (caller memory) falls back to the copy. A numpy array given to the Python module is
borrowed, not copied (\`Volume::borrow\`), and on a CPU device it is the device buffer too.

Measured with \`/usr/bin/time -v vishist histogram ct512.nhdr --ray-spacing 4 --step 4 --json out.json\` on a
512 × 512 × 400 int16 CT synthesised from cthead (tiled 2 × 2 × 4 and cut to 400 slices, raw NRRD, 209715200 bytes;
not committed), PoCL's kernel cache warm, the shared machine:

| binary | peak resident bytes | peak / volume |
|---|---|---|
| before (main at bca6677) | 627 032 064 (612 336 KiB) | **2.92×** |
| after (device volume over the host bytes) | 417 652 736 (407 864 KiB) | **1.99×** |
| after (OpenImageIO loaded only for images; the make_ct512.py CT, docs/performance.md "Peak memory") | 310 280 192 (303 008 KiB) | **1.48×** |

The histograms are identical (the JSON files differ only in \`timing_ms\`). What remains beyond the volume is fixed:
the same command on neghip (287 496 bytes) peaks at 209 348 KiB — PoCL, LLVM and the CLI's libraries — and reading
ct512 alone (\`read_volume_probe\`) peaks at 220 688 KiB (1.05×). So the part that grows with the volume went from
two copies (the Volume and PoCL's device copy) to **one**: 612 336 ≈ 209 348 + 2 × 204 800 KiB before,
407 864 ≈ 209 348 + 204 800 KiB after. Those fixed ~204 MB were mostly OpenImageIO's
~260 libraries, loaded at start-up though \`histogram\` draws no image; the executable now loads them only for images,
which leaves ~98 MB fixed (PoCL and LLVM) and **meets the ≤ 1.5× target (1.48×)** with PoCL's kernel cache warm
(2.16× on the very first build of a kernel; breakdown in docs/performance.md, "Peak memory of \`histogram\`").

## Hostile inputs

| suite | what | passed |
|---|---|---|
| \`Files/NumberKey.*\` (tests/core) | one out-of-range, fractional or mistyped number per key of the histogram, goal, TF and TF-table files (issue 12's reproducers among them) | $keys |
| \`ReaderErrors.*\` (tests/io) | hand-made malformed, truncated, lying and unsupported volume files | $reader_errors |
| \`ReaderRobustness.*\` (tests/io) | every truncation and 400 random bit flips of each format's sample file | $mutations |
| \`fuzz_corpus_replay\` | the fuzz seed corpus and what the fuzzers kept, through the fuzz entry points | see below |

$replay

## Fuzzing (libFuzzer, ASan + UBSan)

\`scripts/fuzz.sh SECONDS\` builds \`build-fuzz\` with clang (\`-DVISHIST_FUZZ=ON\`) and fuzzes each target SECONDS
seconds from \`tests/fuzz/corpus\` (the seconds column is libFuzzer's own "Done N runs in S seconds"). Each
execution writes the input to a file and reads it through the CLI's readers, under ASan + UBSan, on the shared
machine, so a few to a few tens of executions per second are expected there.${fuzz_run:+ Last campaign: \`${fuzz_run}\`
(with FUZZ_JOBS=N, N targets share the machine at once, each for SECONDS of wall time).} No crash, sanitizer report or broken promise
(an error that is not one line naming the file) was found where the crash column says 0.

| target | seconds | executions | corpus inputs | crashes |
|---|---|---|---|---|
$fuzz_rows
## Faults

| suite | faults | passed |
|---|---|---|
| \`OutputFile.*\` (tests/core) | symlink chain, dangling symlink, symlink loop, FIFO, private character device behind a symlink, \`-\`, directory, RLIMIT_FSIZE (4 KiB), unwritable folder (as nobody) | $outputs |
| \`ReliabilityCli.*\` (tests/cli) | \`--json\` through a symlink, into a FIFO and to \`-\`; \`ulimit -f 2\`; unwritable folder; SIGINT 3 s into a sweep; a 256 KiB device limit; issue 12's \`goal\`/\`distance\` reproducers | $faults |
| \`InterruptCli.*\` (tests/cli) | SIGINT once the first \`--progress\` line of \`histogram --views 1000\`, \`render --size 2000 2000 --step 0.05\` and \`optimize --method ga\` has appeared: exit 130, one line, no JSON, CSV, PNG, TF, report or temporary file | $interrupts |
| \`DeviceLimits.*\` (tests/render) | volume above the largest allocation, buffers above global memory, a launch rejected mid-run (CL_INVALID_WORK_GROUP_SIZE) | $limits |

## Exact ties

\`ExactTies.*\` (tests/render): $ties passed. Samples where the kernel's rule and a direct double evaluation of the
SPEC pick different voxels (all within 1e-9 voxel of a tie or a face):

$tie_lines

## Sanitizers

\`nice -n 10 scripts/sanitize.sh\` builds everything, the Python module included, with ASan + UBSan (g++ 12,
\`-fsanitize=address,undefined -fno-sanitize-recover=undefined\`, RelWithDebInfo) into \`build-asan\` and runs the
whole CTest suite once: the tests labelled \`datasets\` too when the data folder is there (\`../shared/data\` or
\`\$VISHIST_DATA\`). The installed example of \`api.install_and_build_example\` is built with the same compiler and
sanitizer flags (it loads the instrumented \`libvishist.so\`), and python3, which is not instrumented, runs pytest
and the \`pip install\` test with g++'s \`libasan.so\` in \`LD_PRELOAD\`, so the module's C++ is checked too. Runtime
options (${sanitize_options:-none recorded}): leak detection is off because PoCL and LLVM keep their compiler
caches and threads until exit; every other finding aborts the test. PoCL's kernels are compiled by PoCL's own LLVM
and are not instrumented: the CPU reference paths and every host-side access are. Last run ${sanitize_date}${sanitize_started:+
(started ${sanitize_started}, the machine shared with other jobs)}${sanitize_command:+, command \`${sanitize_command}\`}:

    $sanitize
${sanitize_total:+    Total test time ${sanitize_total} (ctest), wall time ${sanitize_wall}
}${sanitize_labels:+
Per CTest label (the time is summed over tests run side by side):

$sanitize_labels
}${sanitize_python:+
The Python tests, under the preloaded runtime:

$sanitize_python
}${sanitize_failed:+
Failed under the sanitizers:
$sanitize_failed
}
$findings
EOF
echo "docs/reliability.md written"

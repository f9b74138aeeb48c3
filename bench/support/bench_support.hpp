// Fixtures shared by the bench programs: one OpenCL runtime per program, the engine volume, the bench TF.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "cl/cl_runtime.hpp"
#include "core/tf_table.hpp"
#include "core/volume.hpp"

namespace vh::bench {

// The device the benchmarks run on: $VISHIST_DEVICE, a substring of "platform: name" as the CLI's --device (see
// `vishist devices`); unset or empty: the default choice (the first GPU, else the first device).
std::optional<std::string> device_filter();
// The runtime every benchmark of one program shares (Google Benchmark calls free functions, so the program owns one
// runtime on device_filter(), made on first use, for its whole run).
ClRuntime& runtime();
// The engine volume's file: $VISHIST_BENCH_VOLUME, else engine from the shared data.
std::string engine_path();
// engine (uint8) as loaded, or its voxels widened to uint16 (v * 257) for the 16-bit case.
const Volume& engine_volume(VoxelType type = VoxelType::UInt8);
// The bench TF of `entries` entries: air (x < 0.1) clear, then a faint ramp with a Gaussian bump at x = 0.7.
TfTable bench_tf(int entries);

// The CT volumes of the adaptive-march benchmarks (bench_adaptive, bench_slab_adaptive): cthead, lidc2_chest_ct and
// engine from the shared data, and the 512 x 512 x 400 CT of scripts/make_ct512.py from $VISHIST_CT512 (an .nhdr)
// when set.
struct Dataset {
    std::string name, path;
    double air_below;  // normalised value below which the TF is transparent (air, lung)
};
std::vector<Dataset> datasets();
// The dataset that a benchmark's argument 0 names, or none: then the benchmark is marked failed with the reason
// (ct512 needs $VISHIST_CT512), and the caller returns.
std::optional<Dataset> dataset_argument(benchmark::State& state);
// The dataset's volume, read once per program.
const Volume& volume_of(const Dataset& d);
// Bone/soft tissue: 0 below `air` (air, lung, fat), a soft-tissue bump and an opaque-ish bone ramp above.
TfTable ct_tf(int entries, double air);
// The median (upper middle) of the timings.
double median(std::vector<double> v);

}  // namespace vh::bench

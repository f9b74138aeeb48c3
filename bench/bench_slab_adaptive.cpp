// The slab march over each slab's brick grid (--march adaptive, render/slab_visibility.hpp) against the full slab
// march, side by side in one run: per CT dataset with its bone/soft-tissue TF (air transparent), one view, slabs
// carried or two passes, interleaved rounds of one compute_in_slabs each way (end to end: the slab cuts, uploads,
// brick grids and launches), medians, the speedup, the samples read / counted by brick / composited, and the
// single-volume CPU default (the packet march with its gate) for scale (docs/scale-out.md).
#include <benchmark/benchmark.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "render/histogram_engine.hpp"
#include "render/slab_visibility.hpp"

namespace {

using namespace vh;
using bench::runtime;
using Clock = std::chrono::steady_clock;

bool same(const std::vector<ViewHistogram>& a, const std::vector<ViewHistogram>& b) {
    bool equal = a.size() == b.size();
    for (std::size_t v = 0; equal && v < a.size(); ++v)
        equal = a[v].visibility_sum == b[v].visibility_sum && a[v].count == b[v].count &&
                a[v].ray_opacity_sum == b[v].ray_opacity_sum && a[v].terminated_rays == b[v].terminated_rays;
    return equal;
}

// args: dataset (bench::datasets), interpolation (0 trilinear, 1 nearest), axis (0: the oblique view (37, 23), 1: the
// view (0, 0) along z, across the slabs), two passes (0: carried, 1: SlabMode::TwoPass), slabs.
void BM_SlabAdaptiveVsFull(benchmark::State& state) {
    const std::optional<bench::Dataset> chosen = bench::dataset_argument(state);
    if (!chosen) return;
    const bench::Dataset& d = *chosen;
    const Volume& volume = bench::volume_of(d);
    HistogramSettings settings;
    settings.interpolation = state.range(1) ? Interpolation::Nearest : Interpolation::Trilinear;
    const std::vector<View> views = state.range(2) ? std::vector<View>{{0, 0}} : std::vector<View>{{37, 23}};
    const SlabMode mode = state.range(3) ? SlabMode::TwoPass : SlabMode::Carry;
    const int slabs = static_cast<int>(state.range(4));
    const TfTable tf = bench::ct_tf(settings.tf_entries, d.air_below);
    KernelConfig full = default_kernel_config(runtime().info().type), adaptive = full;
    adaptive.adaptive_march = true;
    HistogramEngine single(runtime(), volume, full);  // the CPU default on the whole volume
    // Warm-up (program builds) and the check: adaptive and full slab marches bitwise equal (and, carried, to the
    // single volume).
    const SlabRun f = compute_in_slabs(runtime(), volume, full, tf, settings, views, slabs, mode);
    const SlabRun a = compute_in_slabs(runtime(), volume, adaptive, tf, settings, views, slabs, mode);
    const std::vector<ViewHistogram> whole = single.compute(tf, settings, views);
    const bool equal = same(a.views, f.views) && (mode == SlabMode::TwoPass || same(a.views, whole));
    // What the adaptive march adds per uploaded slab: its brick grid (kernels/brick_grid.cl), here for every slab once.
    double grids_ms = 0.0;
    for (int s = 0; s < slabs; ++s)
        grids_ms += UploadedSlab(runtime(), volume, slab_bounds(volume.dims[2], slabs), s)
                        .device()
                        .brick_grid(adaptive.brick_size)
                        ->build_ms;
    std::vector<double> full_ms, adaptive_ms, single_ms, full_kernel_ms, adaptive_kernel_ms;
    int round = 0;
    for (auto _ : state) {
        for (int i = 0; i < 3; ++i) {
            const int c = (i + round) % 3;
            const auto t0 = Clock::now();
            if (c == 0) full_kernel_ms.push_back(compute_in_slabs(runtime(), volume, full, tf, settings, views, slabs, mode).kernel_ms);
            if (c == 1)
                adaptive_kernel_ms.push_back(
                    compute_in_slabs(runtime(), volume, adaptive, tf, settings, views, slabs, mode).kernel_ms);
            if (c == 2) benchmark::DoNotOptimize(single.compute(tf, settings, views));
            (c == 0 ? full_ms : c == 1 ? adaptive_ms : single_ms)
                .push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        ++round;
    }
    state.counters["full_slab_ms"] = bench::median(full_ms);
    state.counters["adaptive_slab_ms"] = bench::median(adaptive_ms);
    state.counters["full_kernel_ms"] = bench::median(full_kernel_ms);  // the slab launches (and class codes)
    state.counters["adaptive_kernel_ms"] = bench::median(adaptive_kernel_ms);
    state.counters["slab_grids_ms"] = grids_ms;  // inside adaptive_kernel_ms (per direction group and pass)
    state.counters["single_default_ms"] = bench::median(single_ms);
    state.counters["adaptive/full"] = bench::median(full_ms) / bench::median(adaptive_ms);
    const double samples = static_cast<double>(a.samples);
    state.counters["samples_M"] = samples / 1e6;
    state.counters["read_share"] = static_cast<double>(a.samples_sampled) / samples;  // the rest counted by brick
    state.counters["composited_share"] = static_cast<double>(a.samples_composited) / samples;
    state.counters["bitwise_equal"] = equal ? 1.0 : 0.0;
    state.SetLabel(d.name + (state.range(1) ? " nearest" : " trilinear") + (state.range(2) ? " axis" : " oblique") +
                   (mode == SlabMode::TwoPass ? " two-pass" : " carried") + " K=" + std::to_string(slabs));
}
BENCHMARK(BM_SlabAdaptiveVsFull)
    ->ArgNames({"dataset", "nearest", "axis", "two_pass", "slabs"})
    ->ArgsProduct({{0, 1, 3}, {0, 1}, {0, 1}, {0, 1}, {4}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

}  // namespace

BENCHMARK_MAIN();

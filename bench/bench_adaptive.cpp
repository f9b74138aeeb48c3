// The adaptive march (brick grid) against the full march, side by side in one run: per dataset, interleaved rounds of
// one histogram each way (end to end: compute() including its uploads), medians, the speedup and the samples skipped
// (docs/performance.md, "Adaptive marching"). CT volumes with a bone/soft-tissue TF whose air is transparent; the
// 512 x 512 x 400 CT of scripts/make_ct512.py is read from $VISHIST_CT512 (an .nhdr) when set.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"

namespace {

using namespace vh;
using Clock = std::chrono::steady_clock;

ClRuntime& runtime() {
    static ClRuntime instance;
    return instance;
}

struct Dataset {
    std::string name, path;
    double air_below;  // normalised value below which the TF is transparent (air, lung)
};

std::vector<Dataset> datasets() {
    const std::string root = VISHIST_SHARED_DATA;
    std::vector<Dataset> out = {{"cthead", root + "/cthead/CThead.nhdr", 0.25},
                                {"lidc2_chest_ct", root + "/lidc2_chest_ct/LIDC2.nhdr", 0.35},
                                {"engine", root + "/engine/engine.nhdr", 0.2}};
    if (const char* ct = std::getenv("VISHIST_CT512")) out.push_back({"ct512", ct, 0.3});
    return out;
}

const Volume& volume_of(const Dataset& d) {
    static std::map<std::string, Volume> cache;
    auto it = cache.find(d.path);
    if (it == cache.end()) it = cache.emplace(d.path, read_volume(d.path)).first;
    return it->second;
}

// Bone/soft tissue: 0 below `air` (air, lung, fat), a soft-tissue bump and an opaque-ish bone ramp above.
TfTable ct_tf(int entries, double air) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        const double soft = 0.05 * std::exp(-std::pow((x - (air + 0.08)) / 0.04, 2));
        const double bone = x > air + 0.2 ? std::min(0.6, (x - air - 0.2) * 3.0) : 0.0;
        tf.alpha[i] = x < air ? 0.0 : std::min(1.0, soft + bone);
    }
    return tf;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// args: dataset index, interpolation (0 trilinear, 1 nearest), views (1 or 72). Each iteration: one compute with the
// full march and one with the adaptive march on engines sharing the volume, alternating which goes first.
void BM_AdaptiveVsFull(benchmark::State& state) {
    const std::vector<Dataset> all = datasets();
    if (state.range(0) >= static_cast<long>(all.size())) {
        state.SkipWithError("dataset not available (set VISHIST_CT512)");
        return;
    }
    const Dataset& d = all[state.range(0)];
    const Volume& volume = volume_of(d);
    HistogramSettings settings;
    settings.interpolation = state.range(1) ? Interpolation::Nearest : Interpolation::Trilinear;
    const std::vector<View> views = state.range(2) > 1 ? view_sweep(static_cast<int>(state.range(2)), 20.0)
                                                       : std::vector<View>{{37, 23}};
    const auto device = upload_volume(runtime(), volume);
    KernelConfig adaptive = default_kernel_config(runtime().info().type), full = adaptive;
    adaptive.adaptive_march = true;
    full.adaptive_march = false;
    HistogramEngine a(device, adaptive), f(device, full);
    const TfTable tf = ct_tf(settings.tf_entries, d.air_below);
    const double grid_ms = device->brick_grid(adaptive.brick_size)->build_ms;
    const auto ra = a.compute(tf, settings, views), rf = f.compute(tf, settings, views);  // warm-up (program builds)
    bool equal = true;
    for (std::size_t v = 0; v < views.size(); ++v)
        equal = equal && ra[v].visibility_sum == rf[v].visibility_sum && ra[v].count == rf[v].count;
    std::vector<double> ta, tf_ms;
    int round = 0;
    for (auto _ : state) {
        for (int side = 0; side < 2; ++side) {
            const bool adaptive_now = (side == 0) == (round % 2 == 0);
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize((adaptive_now ? a : f).compute(tf, settings, views));
            (adaptive_now ? ta : tf_ms).push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        ++round;
    }
    const EngineTiming& t = a.last_timing();
    state.counters["full_ms"] = median(tf_ms);
    state.counters["adaptive_ms"] = median(ta);
    state.counters["speedup"] = median(tf_ms) / median(ta);
    state.counters["sampled_%"] = 100.0 * static_cast<double>(t.samples_sampled) / static_cast<double>(t.samples);
    state.counters["composited_%"] = 100.0 * static_cast<double>(t.samples_composited) / static_cast<double>(t.samples);
    state.counters["Msamples"] = static_cast<double>(t.samples) / 1e6;
    state.counters["grid_ms"] = grid_ms;
    state.counters["bitwise_equal"] = equal ? 1 : 0;
    state.SetLabel(d.name + (settings.interpolation == Interpolation::Nearest ? " nearest" : " trilinear") + " " +
                   runtime().info().name);
}
BENCHMARK(BM_AdaptiveVsFull)
    ->ArgNames({"dataset", "nearest", "views"})
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
// The 72-view sweep of the 512^2 CT (and cthead), full against adaptive.
BENCHMARK(BM_AdaptiveVsFull)
    ->ArgNames({"dataset", "nearest", "views"})
    ->Args({0, 0, 72})
    ->Args({3, 0, 72})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// Brick size: the adaptive march with 4^3, 8^3 and 16^3 bricks against the full march, one view, interleaved.
void BM_BrickSize(benchmark::State& state) {
    const std::vector<Dataset> all = datasets();
    const Dataset& d = all[state.range(0)];
    const Volume& volume = volume_of(d);
    HistogramSettings settings;
    const std::vector<View> views = {{37, 23}};
    const auto device = upload_volume(runtime(), volume);
    KernelConfig adaptive = default_kernel_config(runtime().info().type), full = adaptive;
    adaptive.brick_size = static_cast<int>(state.range(1));
    adaptive.adaptive_march = true;
    full.adaptive_march = false;
    HistogramEngine a(device, adaptive), f(device, full);
    const TfTable tf = ct_tf(settings.tf_entries, d.air_below);
    a.compute(tf, settings, views);
    f.compute(tf, settings, views);
    std::vector<double> ta, tf_ms;
    for (auto _ : state) {
        for (HistogramEngine* e : {&a, &f}) {
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize(e->compute(tf, settings, views));
            (e == &a ? ta : tf_ms).push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
    }
    state.counters["adaptive_ms"] = median(ta);
    state.counters["speedup"] = median(tf_ms) / median(ta);
    state.counters["sampled_%"] =
        100.0 * static_cast<double>(a.last_timing().samples_sampled) / static_cast<double>(a.last_timing().samples);
    state.SetLabel(d.name);
}
BENCHMARK(BM_BrickSize)
    ->ArgNames({"dataset", "brick"})
    ->ArgsProduct({{0, 1}, {4, 8, 16}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

}  // namespace

BENCHMARK_MAIN();

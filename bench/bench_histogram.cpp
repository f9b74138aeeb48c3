// Throughput of the visibility-histogram kernel against local ceilings: a sampling-only kernel and a plain
// multithreaded C++ loop doing the same work, measured side by side in one run (docs/performance.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <thread>

#include "bench_support.hpp"
#include "cl/cl_runtime.hpp"
#include "io/volume_reader.hpp"
#include "render/cpu_reference.hpp"
#include "render/histogram_engine.hpp"
#include "render/view_geometry.hpp"
#include "search/search.hpp"

namespace {

using namespace vh;
using bench::bench_tf;
using bench::engine_volume;
using bench::runtime;

// args: voxel type (0 uint8, 1 uint16), interpolation (0 trilinear, 1 nearest), view (0 axis, 1 oblique), bins,
// precision (0 double, 1 float)
void BM_HistogramKernel(benchmark::State& state) {
    const Volume& volume = engine_volume(state.range(0) ? VoxelType::UInt16 : VoxelType::UInt8);
    HistogramSettings settings;
    settings.interpolation = state.range(1) ? Interpolation::Nearest : Interpolation::Trilinear;
    settings.bins = static_cast<int>(state.range(3));
    const View view = state.range(2) ? View{37, 23} : View{0, 0};
    KernelConfig config = default_kernel_config(runtime().info().type);
    config.double_accumulation = state.range(4) == 0;
    config.adaptive_march = false;  // the full march's throughput (bench_adaptive compares the adaptive one)
    HistogramEngine engine(runtime(), volume, config);
    const TfTable tf = bench_tf(settings.tf_entries);
    engine.compute(tf, settings, {view});  // warm-up: program build and first touch
    double samples = 0, seconds = 0;
    for (auto _ : state) {
        engine.compute(tf, settings, {view});
        samples += static_cast<double>(engine.last_timing().samples);
        seconds += engine.last_timing().kernel_ms / 1000.0;
    }
    state.counters["Msamples/s"] = samples / seconds / 1e6;
    state.SetLabel(runtime().info().name);
}
// Ceiling 1: the sampling-only kernel (same grid, clipping and sampling; no classification, no histogram).
void BM_SamplingOnlyKernel(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    HistogramSettings settings;
    settings.interpolation = state.range(0) ? Interpolation::Nearest : Interpolation::Trilinear;
    const View view = state.range(1) ? View{37, 23} : View{0, 0};
    HistogramEngine engine(runtime(), volume);
    engine.compute(bench_tf(settings.tf_entries), settings, {view});
    const double samples = static_cast<double>(engine.last_timing().samples);
    engine.sample_only_ms(settings, view);
    double seconds = 0;
    for (auto _ : state) seconds += engine.sample_only_ms(settings, view) / 1000.0;
    state.counters["Msamples/s"] = samples * state.iterations() / seconds / 1e6;
}
BENCHMARK(BM_SamplingOnlyKernel)->ArgNames({"nearest", "oblique"})->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

BENCHMARK(BM_HistogramKernel)
    ->ArgNames({"u16", "nearest", "oblique", "bins", "float"})
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1}, {32, 256, 4096}, {0}})
    ->ArgsProduct({{0}, {0, 1}, {1}, {256}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

// A 72-view sweep in one launch: histograms per second.
void BM_Sweep(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    HistogramSettings settings;
    settings.ray_spacing = static_cast<double>(state.range(0));
    HistogramEngine engine(runtime(), volume);
    const TfTable tf = bench_tf(settings.tf_entries);
    const auto views = view_sweep(72, 0.0);
    engine.compute(tf, settings, {views[0]});
    for (auto _ : state) engine.compute(tf, settings, views);
    state.counters["histograms/s"] = benchmark::Counter(72.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// A GA generation: 60 TFs at one view through compute_many (run cache built once, outside the timing), against 60
// full-kernel histograms in the same run.
std::vector<TfTable> population(int count, int entries) {
    std::vector<TfTable> tfs(count, bench_tf(entries));
    for (int p = 0; p < count; ++p)
        for (int i = 0; i < entries; ++i) tfs[p].alpha[i] = std::min(1.0, tfs[p].alpha[i] * (0.5 + (p * 37 + i * 11) % 17 / 8.0));
    return tfs;
}

void BM_PopulationCached(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    HistogramSettings settings;
    settings.ray_spacing = static_cast<double>(state.range(0));
    HistogramEngine engine(runtime(), volume);
    const auto tfs = population(60, settings.tf_entries);
    engine.compute_many(tfs, settings, {0, 0});
    for (auto _ : state) engine.compute_many(tfs, settings, {0, 0});
    const auto info = *engine.run_cache_info();
    state.counters["histograms/s"] = benchmark::Counter(60.0 * state.iterations(), benchmark::Counter::kIsRate);
    state.counters["cache_build_ms"] = info.build_ms;
    state.counters["samples_per_run"] = static_cast<double>(info.samples) / static_cast<double>(info.runs);
}
BENCHMARK(BM_PopulationCached)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// A new TF at one view (an editor's edit), engine at ray spacing 1, view (0, 0): single = 1 walks the compacted run
// cache (kernels/single_tf.cl), 0 the population launch of 8 lanes as before; caches built outside the timing.
void BM_OneTfCached(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    HistogramSettings settings;
    KernelConfig config = default_kernel_config(runtime().info().type);
    config.single_tf_path = state.range(0) == 1;
    HistogramEngine engine(runtime(), volume, config);
    const auto tfs = population(60, settings.tf_entries);
    engine.compute_many({tfs[0]}, settings, {0, 0});
    std::size_t next = 0;
    for (auto _ : state) benchmark::DoNotOptimize(engine.compute_many({tfs[next++ % tfs.size()]}, settings, {0, 0}));
    const auto info = *engine.run_cache_info();
    state.counters["histograms/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["runs"] = static_cast<double>(info.runs);
}
BENCHMARK(BM_OneTfCached)->ArgName("single")->Arg(0)->Arg(1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// A GA generation on a multi-view goal: 60 TFs on 8 yaws. one_launch = 1: compute_many_views (all views' run caches
// concatenated, one launch; caches built once outside the timing); 0: compute_many per view, as without multi-view
// support (it keeps one view's cache, so each view rebuilds its cache).
void BM_PopulationViews(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    HistogramEngine engine(runtime(), volume);
    const auto tfs = population(60, settings.tf_entries);
    std::vector<View> views;
    for (int v = 0; v < 8; ++v) views.push_back({45.0 * v, 0.0});
    const bool one_launch = state.range(0) == 1;
    if (one_launch) engine.compute_many_views(tfs, settings, views);
    for (auto _ : state) {
        if (one_launch) benchmark::DoNotOptimize(engine.compute_many_views(tfs, settings, views).size());
        else
            for (const View& v : views) benchmark::DoNotOptimize(engine.compute_many(tfs, settings, v).size());
    }
    state.counters["histograms/s"] = benchmark::Counter(480.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PopulationViews)->ArgName("one_launch")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_PopulationFullKernel(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    HistogramSettings settings;
    settings.ray_spacing = static_cast<double>(state.range(0));
    HistogramEngine engine(runtime(), volume);
    const auto tfs = population(60, settings.tf_entries);
    engine.compute(tfs[0], settings, {{0, 0}});
    for (auto _ : state)
        for (const auto& tf : tfs) engine.compute(tf, settings, {{0, 0}});
    state.counters["histograms/s"] = benchmark::Counter(60.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PopulationFullKernel)->ArgName("ray_spacing")->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// A default GA run (P = 60, 20 generations, EMD) on engine at ray spacing 1, wall time including the run-cache build.
void BM_GeneticAlgorithm(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    SearchRequest request;
    request.method = SearchMethod::Genetic;
    request.settings.ray_spacing = 1.0;
    request.start.entries = request.settings.tf_entries;
    for (int i = 0; i < request.start.entries; ++i) request.start.alpha.push_back(0.1 * (i + 0.5) / request.start.entries);
    request.interval = {0.5, 0.8};
    request.amount = {GoalKind::Scale, 2.0};
    double evaluations = 0;
    for (auto _ : state) {
        HistogramEngine engine(runtime(), volume);  // a fresh engine: the run cache is built inside the timing
        const SearchOutcome outcome = run_search(engine, request);
        evaluations += static_cast<double>(outcome.evaluations);
    }
    state.counters["evaluations"] = evaluations / state.iterations();
    state.counters["histograms/s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GeneticAlgorithm)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);

// Ceiling 2: a plain C++ loop doing the same work as the kernel (float sampling, run accumulation, per-thread
// histograms), on all hardware threads.
double plain_loop_histogram(const Volume& volume, const TfTable& tf, const HistogramSettings& settings, const View& view,
                            std::vector<double>& sums, std::vector<std::uint64_t>& counts) {
    const ViewGeometry g = make_view_geometry(volume, view, settings.step, settings.ray_spacing);
    const auto [lo, hi] = std::pair{0.0, 255.0};
    const int bins = settings.bins, entries = tf.entries;
    const auto pairs = corrected_tf_pairs(tf, settings.step);
    const int nx = static_cast<int>(volume.dims[0]), ny = static_cast<int>(volume.dims[1]), nz = static_cast<int>(volume.dims[2]);
    const auto* voxels = reinterpret_cast<const std::uint8_t*>(volume.data.data());
    const bool nearest = settings.interpolation == Interpolation::Nearest;
    const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::vector<double>> part_sum(threads, std::vector<double>(bins));
    std::vector<std::vector<std::uint64_t>> part_count(threads, std::vector<std::uint64_t>(bins));
    std::vector<double> part_samples(threads);
    auto to_voxel = [&](glm::dvec3 p) {
        return glm::vec3(p.x / volume.spacing[0] + nx / 2.0 - 0.5, p.y / volume.spacing[1] + ny / 2.0 - 0.5,
                         p.z / volume.spacing[2] + nz / 2.0 - 0.5);
    };
    const glm::vec3 step = to_voxel(g.step * g.direction) - to_voxel(glm::dvec3(0));
    auto work = [&](int t) {
        auto& sum = part_sum[t];
        auto& count = part_count[t];
        double n = 0;
        for (int b = t; b < g.height; b += threads)
            for (int a = 0; a < g.width; ++a) {
                const glm::vec3 start = to_voxel(g.ray_origin(a, b));
                // clip once against [-0.5, n-0.5]
                float s0 = -1e30f, s1 = 1e30f;
                const float up[3] = {nx - 0.5f, ny - 0.5f, nz - 0.5f};
                bool miss = false;
                for (int ax = 0; ax < 3; ++ax) {
                    if (step[ax] != 0.0f) {
                        float u = (-0.5f - start[ax]) / step[ax], v = (up[ax] - start[ax]) / step[ax];
                        s0 = std::max(s0, std::min(u, v));
                        s1 = std::min(s1, std::max(u, v));
                    } else if (start[ax] < -0.5f || start[ax] > up[ax]) miss = true;
                }
                if (miss || s0 > s1) continue;
                const int k0 = std::max(0, static_cast<int>(std::ceil(s0 - 0.5f)));
                const int k1 = std::min(g.samples_per_ray - 1, static_cast<int>(std::floor(s1 - 0.5f)));
                double transmittance = 1.0, run = 0.0;
                int run_bin = -1;
                std::uint32_t run_n = 0;
                for (int k = k0; k <= k1; ++k) {
                    const glm::vec3 c = start + (k + 0.5f) * step;
                    float f;
                    if (nearest) {
                        const int i = std::clamp(static_cast<int>(std::floor(c.x + 0.5f)), 0, nx - 1);
                        const int j = std::clamp(static_cast<int>(std::floor(c.y + 0.5f)), 0, ny - 1);
                        const int l = std::clamp(static_cast<int>(std::floor(c.z + 0.5f)), 0, nz - 1);
                        f = voxels[i + nx * (j + ny * l)];
                    } else {
                        const glm::vec3 cc = glm::clamp(c, glm::vec3(0), glm::vec3(nx - 1, ny - 1, nz - 1));
                        const int i = std::min(static_cast<int>(cc.x), nx - 2), j = std::min(static_cast<int>(cc.y), ny - 2),
                                  l = std::min(static_cast<int>(cc.z), nz - 2);
                        const float wx = cc.x - i, wy = cc.y - j, wz = cc.z - l;
                        const std::uint8_t* p = voxels + i + nx * (j + ny * l);
                        const int sy = nx, sz = nx * ny;
                        const float c00 = p[0] + wx * (p[1] - p[0]), c10 = p[sy] + wx * (p[sy + 1] - p[sy]);
                        const float c01 = p[sz] + wx * (p[sz + 1] - p[sz]),
                                    c11 = p[sz + sy] + wx * (p[sz + sy + 1] - p[sz + sy]);
                        const float c0 = c00 + wy * (c10 - c00), c1 = c01 + wy * (c11 - c01);
                        f = c0 + wz * (c1 - c0);
                    }
                    const float rel = static_cast<float>(f - lo);
                    const int bin = std::clamp(static_cast<int>(rel * bins / static_cast<float>(hi - lo)), 0, bins - 1);
                    const int entry = std::clamp(static_cast<int>(rel * entries / static_cast<float>(hi - lo)), 0, entries - 1);
                    if (bin != run_bin) {
                        if (run_bin >= 0) sum[run_bin] += run, count[run_bin] += run_n;
                        run_bin = bin, run = 0.0, run_n = 0;
                    }
                    ++run_n;
                    run += transmittance * pairs[2 * entry];
                    transmittance *= pairs[2 * entry + 1];
                }
                if (run_bin >= 0) sum[run_bin] += run, count[run_bin] += run_n;
                n += k1 - k0 + 1;
            }
        part_samples[t] = n;
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (auto& th : pool) th.join();
    sums.assign(bins, 0.0);
    counts.assign(bins, 0);
    double samples = 0;
    for (int t = 0; t < threads; ++t) {
        for (int b = 0; b < bins; ++b) sums[b] += part_sum[t][b], counts[b] += part_count[t][b];
        samples += part_samples[t];
    }
    return samples;
}

void BM_PlainLoop(benchmark::State& state) {
    const Volume& volume = engine_volume(VoxelType::UInt8);
    HistogramSettings settings;
    settings.interpolation = state.range(0) ? Interpolation::Nearest : Interpolation::Trilinear;
    const View view = state.range(1) ? View{37, 23} : View{0, 0};
    const TfTable tf = bench_tf(settings.tf_entries);
    std::vector<double> sums;
    std::vector<std::uint64_t> counts;
    double samples = 0;
    for (auto _ : state) samples += plain_loop_histogram(volume, tf, settings, view, sums, counts);
    state.counters["Msamples/s"] = benchmark::Counter(samples / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlainLoop)->ArgNames({"nearest", "oblique"})->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();

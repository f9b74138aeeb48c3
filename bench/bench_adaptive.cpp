// The adaptive march (brick grid) and the count cache (the sums-only marches of visibility.cl and
// visibility_packet_sums.cl) against the full march (visibility.cl's and the packet kernel's), side by side in one
// run: per dataset, interleaved rounds of one histogram each way (end to end: compute() including its uploads),
// medians, the speedup and the samples skipped; the sums-only rule, the packet shape and the 72-view sweep
// (docs/performance.md, "Adaptive marching"). CT volumes with a bone/soft-tissue TF whose air is transparent; the
// 512 x 512 x 400 CT of scripts/make_ct512.py is read from $VISHIST_CT512 (an .nhdr) when set.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "bench_support.hpp"
#include "cl/cl_runtime.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"

namespace {

using namespace vh;
using bench::runtime;
using Clock = std::chrono::steady_clock;

// The CT datasets, their bone/soft-tissue TF and medians (bench_support.hpp), shared with bench_slab_adaptive.
using bench::ct_tf;
using bench::Dataset;
using bench::dataset_argument;
using bench::median;
using bench::volume_of;

// The contenders of BM_AdaptiveVsFull, on engines sharing one device volume.
enum Contender { kScalarFull, kPacketFull, kAdaptive, kCached, kPacketSums, kPacketSums4, kPacketNoGate, kContenders };
const char* const kContenderNames[kContenders] = {"scalar_full", "packet_full", "adaptive",     "cached",
                                                  "packet_sums", "packet_sums_brick4", "packet_nogate"};

// args: dataset index, interpolation (0 trilinear, 1 nearest), views (1 or 72), axis (0: the oblique view (37, 23),
// 1: the axis view (0, 0), along z). Each iteration: one compute by each contender, the order rotating per round:
// visibility.cl's full march (the full march when issue 11 was filed), visibility_packet.cl's full march (the CPU
// default), the adaptive march counting (a first TF), visibility.cl's sums-only march with the counts of an earlier
// TF cached (a second TF: clear bricks skipped), visibility_packet_sums.cl's sums-only march with the counts
// cached (the CPU default for a second TF), and the packet full march without the gate (packet_gate_min_clear above
// 1: the CPU default for a first TF before the gate; packet_full is today's default, with it).
void BM_AdaptiveVsFull(benchmark::State& state) {
    const std::optional<Dataset> chosen = dataset_argument(state);
    if (!chosen) return;
    const Dataset& d = *chosen;
    const Volume& volume = volume_of(d);
    HistogramSettings settings;
    settings.interpolation = state.range(1) ? Interpolation::Nearest : Interpolation::Trilinear;
    const std::vector<View> views = state.range(2) > 1 ? view_sweep(static_cast<int>(state.range(2)), 20.0)
                                    : state.range(3)   ? std::vector<View>{{0, 0}}
                                                       : std::vector<View>{{37, 23}};
    const auto device = upload_volume(runtime(), volume);
    KernelConfig base = default_kernel_config(runtime().info().type);
    base.count_cache = false;
    std::vector<KernelConfig> configs(kContenders, base);
    configs[kScalarFull].packet_kernel = false;
    configs[kAdaptive].adaptive_march = true;
    configs[kCached].count_cache = true;
    configs[kCached].packet_kernel = false;       // visibility.cl's sums-only march
    configs[kCached].sums_only_min_clear = 0.0;  // the sums-only march whatever the share of clear bricks
    configs[kPacketSums].count_cache = true;
    configs[kPacketSums].sums_only_min_clear = 0.0;
    configs[kPacketSums4] = configs[kPacketSums];
    configs[kPacketSums4].brick_size = 4;  // the same march over 4^3 bricks
    configs[kPacketNoGate].packet_gate_min_clear = 2.0;  // never
    std::vector<std::unique_ptr<HistogramEngine>> engines;
    // The 4^3 contender on a device volume of its own: a DeviceVolume keeps one brick grid, so sharing it would rebuild
    // the 8^3 grid inside the timed compute of whichever contender uses it next (mostly the gate's: s7-near found it).
    const auto device4 = upload_volume(runtime(), volume);
    for (int c = 0; c < kContenders; ++c)
        engines.push_back(std::make_unique<HistogramEngine>(c == kPacketSums4 ? device4 : device, configs[c]));
    const TfTable tf = ct_tf(settings.tf_entries, d.air_below);
    const double grid_ms = device->brick_grid(base.brick_size)->build_ms;
    // Warm-up (program builds); the cached engine's first TF (a softer one) leaves the counts in its cache.
    TfTable first_tf = tf;
    for (double& a : first_tf.alpha) a *= 0.5;
    engines[kCached]->compute(first_tf, settings, views);
    engines[kPacketSums]->compute(first_tf, settings, views);
    engines[kPacketSums4]->compute(first_tf, settings, views);
    std::vector<std::vector<ViewHistogram>> results;
    for (auto& e : engines) results.push_back(e->compute(tf, settings, views));
    bool equal = engines[kCached]->last_timing().counts_cached && engines[kPacketSums]->last_timing().counts_cached &&
                 engines[kPacketSums4]->last_timing().counts_cached;
    for (int c = 1; c < kContenders; ++c)
        for (std::size_t v = 0; v < views.size(); ++v)
            equal = equal && results[c][v].visibility_sum == results[0][v].visibility_sum &&
                    results[c][v].count == results[0][v].count &&
                    results[c][v].ray_opacity_sum == results[0][v].ray_opacity_sum &&
                    results[c][v].terminated_rays == results[0][v].terminated_rays;
    std::vector<std::vector<double>> ms(kContenders);
    int round = 0;
    for (auto _ : state) {
        for (int i = 0; i < kContenders; ++i) {
            const int c = (i + round) % kContenders;
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize(engines[c]->compute(tf, settings, views));
            ms[c].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        ++round;
    }
    for (int c = 0; c < kContenders; ++c) state.counters[std::string(kContenderNames[c]) + "_ms"] = median(ms[c]);
    state.counters["adaptive/scalar"] = median(ms[kScalarFull]) / median(ms[kAdaptive]);
    state.counters["adaptive/packet"] = median(ms[kPacketFull]) / median(ms[kAdaptive]);
    state.counters["cached/scalar"] = median(ms[kScalarFull]) / median(ms[kCached]);
    state.counters["cached/packet"] = median(ms[kPacketFull]) / median(ms[kCached]);
    state.counters["psums/scalar"] = median(ms[kScalarFull]) / median(ms[kPacketSums]);
    state.counters["psums/packet"] = median(ms[kPacketFull]) / median(ms[kPacketSums]);
    state.counters["psums/cached"] = median(ms[kCached]) / median(ms[kPacketSums]);
    state.counters["psums4/packet"] = median(ms[kPacketFull]) / median(ms[kPacketSums4]);
    state.counters["psums4/scalar"] = median(ms[kScalarFull]) / median(ms[kPacketSums4]);
    state.counters["gate/nogate"] = median(ms[kPacketNoGate]) / median(ms[kPacketFull]);
    state.counters["gate/scalar"] = median(ms[kScalarFull]) / median(ms[kPacketFull]);
    state.counters["nogate/scalar"] = median(ms[kScalarFull]) / median(ms[kPacketNoGate]);
    const EngineTiming& t = engines[kAdaptive]->last_timing();
    const EngineTiming& tc = engines[kCached]->last_timing();
    const double samples = static_cast<double>(t.samples);
    state.counters["sampled_%"] = 100.0 * static_cast<double>(t.samples_sampled) / samples;
    state.counters["composited_%"] = 100.0 * static_cast<double>(t.samples_composited) / samples;
    state.counters["cached_sampled_%"] = 100.0 * static_cast<double>(tc.samples_sampled) / samples;
    state.counters["psums_sampled_%"] =
        100.0 * static_cast<double>(engines[kPacketSums]->last_timing().samples_sampled) / samples;
    state.counters["Msamples"] = samples / 1e6;
    state.counters["gate_sampled_%"] =
        100.0 * static_cast<double>(engines[kPacketFull]->last_timing().samples_sampled) / samples;
    state.counters["gate_composited_%"] =
        100.0 * static_cast<double>(engines[kPacketFull]->last_timing().samples_composited) / samples;
    // The march kernels' own time (EngineTiming::kernel_ms of the last compute; the rest is the end-to-end overhead:
    // uploads, class codes, the clear share).
    state.counters["packet_full_kernel_ms"] = engines[kPacketFull]->last_timing().kernel_ms;
    state.counters["psums_kernel_ms"] = engines[kPacketSums]->last_timing().kernel_ms;
    state.counters["clear_bricks_%"] = 100.0 * tc.clear_brick_share;
    state.counters["grid_ms"] = grid_ms;
    state.counters["bitwise_equal"] = equal ? 1 : 0;
    state.SetLabel(d.name + (settings.interpolation == Interpolation::Nearest ? " nearest" : " trilinear") +
                   (state.range(3) ? " axis" : " oblique") + " " + runtime().info().name);
}
BENCHMARK(BM_AdaptiveVsFull)
    ->ArgNames({"dataset", "nearest", "views", "axis"})
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}, {1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
// A first TF with nearest sampling, end to end (compute()), per dataset and view: visibility.cl's full march (the full
// march when issue 11 was filed), the CPU default (the packet march with the gate) and the packet march without the
// gate, 11 interleaved rounds, medians of the per-round ratios in wall-clock and in CPU time of the process (all
// threads: on a machine shared with other jobs the CPU time counts each contender's own work; docs/performance.md,
// "Nearest sampling: reads ahead").
double process_cpu_ms() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return 1e3 * static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-3 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
void BM_FirstTfNearest(benchmark::State& state) {
    const std::optional<Dataset> chosen = dataset_argument(state);
    if (!chosen) return;
    const Dataset& d = *chosen;
    HistogramSettings settings;
    settings.interpolation = Interpolation::Nearest;
    const std::vector<View> views = state.range(1) ? std::vector<View>{{0, 0}} : std::vector<View>{{37, 23}};
    const auto device = upload_volume(runtime(), volume_of(d));
    KernelConfig base = default_kernel_config(runtime().info().type);
    base.count_cache = false;
    std::vector<KernelConfig> configs(3, base);  // scalar full, the CPU default (gate), no gate
    configs[0].packet_kernel = false;
    configs[2].packet_gate_min_clear = 2.0;
    std::vector<std::unique_ptr<HistogramEngine>> engines;
    for (const KernelConfig& c : configs) engines.push_back(std::make_unique<HistogramEngine>(device, c));
    const TfTable tf = ct_tf(settings.tf_entries, d.air_below);
    std::vector<std::vector<ViewHistogram>> results;
    for (auto& e : engines) results.push_back(e->compute(tf, settings, views));  // warm-up: program builds
    bool equal = true;
    for (int c = 1; c < 3; ++c)
        equal = equal && results[c][0].visibility_sum == results[0][0].visibility_sum &&
                results[c][0].count == results[0][0].count &&
                results[c][0].ray_opacity_sum == results[0][0].ray_opacity_sum;
    std::vector<std::vector<double>> wall(3), cpu(3);
    int round = 0;
    for (auto _ : state) {
        for (int i = 0; i < 3; ++i) {
            const int c = (i + round) % 3;
            const double cpu0 = process_cpu_ms();
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize(engines[c]->compute(tf, settings, views));
            wall[c].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            cpu[c].push_back(process_cpu_ms() - cpu0);
        }
        ++round;
    }
    auto ratio = [](const std::vector<double>& num, const std::vector<double>& den) {
        std::vector<double> r;
        for (std::size_t i = 0; i < num.size(); ++i) r.push_back(num[i] / den[i]);
        return median(r);
    };
    state.counters["scalar_ms"] = median(wall[0]);
    state.counters["gate_ms"] = median(wall[1]);
    state.counters["nogate_ms"] = median(wall[2]);
    state.counters["gate_kernel_ms"] = engines[1]->last_timing().kernel_ms;
    state.counters["gate/scalar"] = ratio(wall[0], wall[1]);
    state.counters["nogate/scalar"] = ratio(wall[0], wall[2]);
    state.counters["gate/scalar_cpu"] = ratio(cpu[0], cpu[1]);
    state.counters["nogate/scalar_cpu"] = ratio(cpu[0], cpu[2]);
    state.counters["gate_sampled_%"] = 100.0 * static_cast<double>(engines[1]->last_timing().samples_sampled) /
                                       static_cast<double>(engines[1]->last_timing().samples);
    state.counters["bitwise_equal"] = equal ? 1 : 0;
    state.SetLabel(d.name + (state.range(1) ? " axis " : " oblique ") + runtime().info().name);
}
BENCHMARK(BM_FirstTfNearest)
    ->ArgNames({"dataset", "axis"})
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(11);

// The 72-view sweep (one TF over all views in one compute), three times, bitwise checked: visibility.cl's full march
// (the full march when issue 11 was filed: the time before), the first sweep on an engine with the CPU default
// configuration (the packet full march with the gate; it counts: a first TF), the same sweep again (the counts
// cached: the sums-only march, a second TF). One round each (a sweep of ct512 takes minutes).
void BM_SweepCountCache(benchmark::State& state) {
    const std::optional<Dataset> chosen = dataset_argument(state);
    if (!chosen) return;
    const Dataset& d = *chosen;
    HistogramSettings settings;
    const std::vector<View> views = view_sweep(static_cast<int>(state.range(1)), 20.0);
    KernelConfig config = default_kernel_config(runtime().info().type);
    config.sums_only_min_clear = 0.0;
    const auto device = upload_volume(runtime(), volume_of(d));
    HistogramEngine engine(device, config);
    KernelConfig scalar_config = config;
    scalar_config.packet_kernel = false;
    scalar_config.count_cache = false;
    HistogramEngine scalar_engine(device, scalar_config);
    const TfTable tf = ct_tf(settings.tf_entries, d.air_below);
    engine.compute(tf, settings, {{37, 23}});  // program builds and the brick grid, outside the timings
    scalar_engine.compute(tf, settings, {{37, 23}});
    double scalar_s = 0, first_s = 0, second_s = 0;
    bool equal = true, cached = false;
    for (auto _ : state) {
        const auto ts = Clock::now();
        const auto scalar = scalar_engine.compute(tf, settings, views);
        const auto t0 = Clock::now();
        const auto first = engine.compute(tf, settings, views);
        const auto t1 = Clock::now();
        const auto second = engine.compute(tf, settings, views);
        const auto t2 = Clock::now();
        cached = engine.last_timing().counts_cached;
        for (std::size_t v = 0; v < views.size(); ++v)
            equal = equal && first[v].visibility_sum == second[v].visibility_sum && first[v].count == second[v].count &&
                    scalar[v].visibility_sum == first[v].visibility_sum && scalar[v].count == first[v].count;
        scalar_s = std::chrono::duration<double>(t0 - ts).count();
        first_s = std::chrono::duration<double>(t1 - t0).count();
        second_s = std::chrono::duration<double>(t2 - t1).count();
    }
    state.counters["scalar_full_s"] = scalar_s;
    state.counters["counting_s"] = first_s;
    state.counters["first/scalar"] = scalar_s / first_s;
    state.counters["cached/scalar"] = scalar_s / second_s;
    state.counters["cached_s"] = second_s;
    state.counters["speedup"] = first_s / second_s;
    state.counters["bitwise_equal"] = equal && cached ? 1 : 0;
    state.counters["cache_bytes"] = static_cast<double>(engine.count_cache().bytes());
    state.SetLabel(d.name + " " + std::to_string(views.size()) + " views " + runtime().info().name);
}
BENCHMARK(BM_SweepCountCache)
    ->ArgNames({"dataset", "views"})
    ->Args({0, 72})
    ->Args({3, 72})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// The rule of HistogramEngine::compute (KernelConfig::sums_only_min_clear): with the counts cached, the packet
// sums-only march against the packet full march as the share of clear bricks falls (the TF clear below `air`
// x 4 / 8 ... of the dataset's air level), one oblique view, interleaved rounds, medians.
void BM_SumsOnlyRule(benchmark::State& state) {
    const std::optional<Dataset> chosen = dataset_argument(state);
    if (!chosen) return;
    const Dataset& d = *chosen;
    HistogramSettings settings;
    settings.interpolation = state.range(2) ? Interpolation::Nearest : Interpolation::Trilinear;
    const std::vector<View> views = {{37, 23}};
    const auto device = upload_volume(runtime(), volume_of(d));
    KernelConfig full = default_kernel_config(runtime().info().type), sums = full;
    full.count_cache = false;
    sums.sums_only_min_clear = 0.0;
    HistogramEngine f(device, full), s(device, sums);
    const TfTable tf = ct_tf(settings.tf_entries, d.air_below * static_cast<double>(state.range(1)) / 8.0);
    s.compute(tf, settings, views);  // the counts
    const auto reference = f.compute(tf, settings, views), cached = s.compute(tf, settings, views);
    const bool equal = s.last_timing().counts_cached &&
                       cached.front().visibility_sum == reference.front().visibility_sum &&
                       cached.front().ray_opacity_sum == reference.front().ray_opacity_sum;
    std::vector<double> tf_ms, ts_ms;
    for (auto _ : state) {
        for (HistogramEngine* e : {&f, &s}) {
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize(e->compute(tf, settings, views));
            (e == &f ? tf_ms : ts_ms).push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
    }
    state.counters["clear_bricks_%"] = 100.0 * s.last_timing().clear_brick_share;
    state.counters["psums/packet"] = median(tf_ms) / median(ts_ms);
    state.counters["packet_full_ms"] = median(tf_ms);
    state.counters["packet_sums_ms"] = median(ts_ms);
    state.counters["bitwise_equal"] = equal ? 1 : 0;
    state.SetLabel(d.name + (settings.interpolation == Interpolation::Nearest ? " nearest" : " trilinear"));
}
BENCHMARK(BM_SumsOnlyRule)
    ->ArgNames({"dataset", "air_eighths", "nearest"})
    ->ArgsProduct({{0, 1, 2}, {0, 2, 4, 6, 8}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

// Packet shape of the packet sums-only march (counts cached): 16 x 1, 8 x 2, 4 x 4 and 2 x 8 lanes, 8 x 8 tiles
// (16 x 4 for 16 x 1), one oblique view, interleaved rounds, medians; the ratio to the CPU default (4 x 4).
void BM_PacketSumsShape(benchmark::State& state) {
    const std::optional<Dataset> chosen = dataset_argument(state);
    if (!chosen) return;
    const Dataset& d = *chosen;
    HistogramSettings settings;
    settings.interpolation = state.range(1) ? Interpolation::Nearest : Interpolation::Trilinear;
    const std::vector<View> views = {{37, 23}};
    const auto device = upload_volume(runtime(), volume_of(d));
    const TfTable tf = ct_tf(settings.tf_entries, d.air_below);
    std::vector<std::unique_ptr<HistogramEngine>> engines;
    const int widths[] = {16, 8, 4, 2};
    for (int w : widths) {
        KernelConfig c = default_kernel_config(runtime().info().type);
        c.sums_only_min_clear = 0.0;
        c.packet_width = w;
        c.packet_tile_width = w == 16 ? 16 : 8;
        c.packet_tile_height = w == 16 ? 4 : 8;
        engines.push_back(std::make_unique<HistogramEngine>(device, c));
        engines.back()->compute(tf, settings, views);  // the counts
        engines.back()->compute(tf, settings, views);  // the sums-only program
    }
    std::vector<std::vector<double>> ms(engines.size());
    int round = 0;
    for (auto _ : state) {
        for (std::size_t i = 0; i < engines.size(); ++i) {
            const std::size_t e = (i + round) % engines.size();
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize(engines[e]->compute(tf, settings, views));
            ms[e].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        }
        ++round;
    }
    for (std::size_t i = 0; i < engines.size(); ++i) {
        const std::string shape = std::to_string(widths[i]) + "x" + std::to_string(16 / widths[i]);
        state.counters[shape + "_ms"] = median(ms[i]);
        state.counters[shape + "_vs_4x4"] = median(ms[2]) / median(ms[i]);
    }
    state.SetLabel(d.name + (settings.interpolation == Interpolation::Nearest ? " nearest" : " trilinear"));
}
BENCHMARK(BM_PacketSumsShape)
    ->ArgNames({"dataset", "nearest"})
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

// Brick size: the adaptive march with 4^3, 8^3 and 16^3 bricks against the full march, one view, interleaved.
void BM_BrickSize(benchmark::State& state) {
    const std::optional<Dataset> chosen = dataset_argument(state);
    if (!chosen) return;
    const Dataset& d = *chosen;
    const Volume& volume = volume_of(d);
    HistogramSettings settings;
    const std::vector<View> views = {{37, 23}};
    const auto device = upload_volume(runtime(), volume);
    KernelConfig adaptive = default_kernel_config(runtime().info().type), full = adaptive;
    adaptive.brick_size = static_cast<int>(state.range(1));
    adaptive.adaptive_march = true;
    adaptive.count_cache = full.count_cache = false;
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

// The histogram kernels against the independent plain C loop ../shared/peers/cref.c, side by side in one run on the
// same volume, rays and samples (cref.c's own scene: a 256^3 synthetic volume, 256 x 256 rays of 256 samples, its
// axis and oblique views plus views along +x and +y, its 256-bin TF). Contenders: cref.c (when the file exists at configure time), visibility.cl,
// visibility_packet.cl with and without hardware gathers, and the sampling-only ceiling. bench/cref_ratios.py runs
// this with interleaved repetitions and prints the median ratios (docs/performance.md).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <numeric>
#include <vector>

#include <sys/resource.h>

#include "bench_support.hpp"
#include "cl/cl_runtime.hpp"
#include "render/cpu_reference.hpp"
#include "render/device_volume.hpp"
#include "render/visibility.hpp"
#if VISHIST_HAVE_CREF
#include "cref_adapter.h"
#endif

namespace {

using namespace vh;
using bench::runtime;
using Clock = std::chrono::steady_clock;

constexpr int kEdge = 256, kWidth = 256, kSamples = 256, kBins = 256;

// CPU seconds used by this process so far, all threads (user + system). On a machine shared with other jobs, samples
// per CPU second compare the contenders' work where wall time mostly measures the scheduler.
double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// cref.c's synthetic volume (its main's formula): a radial ramp with waves and seeded noise, as uint8 or uint16.
const Volume& cube(bool wide) {
    static std::map<bool, Volume> cache;
    auto it = cache.find(wide);
    if (it != cache.end()) return it->second;
    Volume v;
    v.dims = {kEdge, kEdge, kEdge};
    v.spacing = {1, 1, 1};
    v.type = wide ? VoxelType::UInt16 : VoxelType::UInt8;
    v.data.resize(static_cast<std::size_t>(kEdge) * kEdge * kEdge * (wide ? 2 : 1));
    std::uint32_t rng = 12345;
    const int n = kEdge;
    for (int z = 0; z < n; z++)
        for (int y = 0; y < n; y++)
            for (int x = 0; x < n; x++) {
                const float s = 256.f / n;
                const float dx = x * s - 127.5f, dy = y * s - 127.5f, dz = z * s - 127.5f;
                const float r = std::sqrt(dx * dx + dy * dy + dz * dz) / 221.7f;
                float f = 0.6f * (1 - r) + 0.2f * std::sin(x * s * 0.05f) * std::cos(y * s * 0.07f) +
                          0.2f * std::sin(z * s * 0.04f + 1);
                rng = rng * 1664525u + 1013904223u;
                f += ((rng >> 8) & 255) / 255.f * 0.04f - 0.02f;
                f = f < 0 ? 0 : f > 1 ? 1 : f;
                const std::size_t i = (static_cast<std::size_t>(z) * n + y) * n + x;
                if (wide) {
                    const std::uint16_t value = static_cast<std::uint16_t>(f * 65535.f + .5f);
                    std::memcpy(&v.data[2 * i], &value, 2);
                } else {
                    v.data[i] = static_cast<std::byte>(static_cast<std::uint8_t>(f * 255.f + .5f));
                }
            }
    return cache.emplace(wide, std::move(v)).first->second;
}

std::shared_ptr<const DeviceVolume> device_cube(bool wide) {
    static std::map<bool, std::shared_ptr<const DeviceVolume>> cache;
    auto& slot = cache[wide];
    if (!slot) slot = upload_volume(runtime(), cube(wide));
    return slot;
}

// cref.c's TF: 256 opacities, one per bin.
std::vector<float> cref_tf() {
    std::vector<float> tf(kBins);
    for (int b = 0; b < kBins; b++) {
        const float x = (b + .5f) / kBins;
        tf[b] = 0.04f * std::exp(-std::pow((x - .45f) / .08f, 2.f)) + 0.05f * std::exp(-std::pow((x - .75f) / .05f, 2.f)) +
                0.002f;
    }
    return tf;
}

// cref.c's mkview: sample s of ray (px, py) at o + px*du + py*dv + s*d.
struct CrefView {
    float o[3], du[3], dv[3], d[3];
};
// Views: 0 cref.c's axis view (along +z), 1 its oblique view (yaw 30, pitch 20), 2 along +x (yaw 90), 3 along +y
// (pitch -90). sin and cos are exact at multiples of 90 degrees, so the x and y views are exactly axis-aligned.
constexpr int kViewCount = 4;
void sin_cos(int degrees, float& s, float& c) {
    if (degrees % 90 == 0) {
        const int quarter = ((degrees / 90) % 4 + 4) % 4;
        s = quarter == 1 ? 1.f : quarter == 3 ? -1.f : 0.f;
        c = quarter == 0 ? 1.f : quarter == 2 ? -1.f : 0.f;
        return;
    }
    const float radians = static_cast<float>(degrees) * static_cast<float>(M_PI) / 180;
    s = std::sin(radians);
    c = std::cos(radians);
}
CrefView cref_view(int view) {
    const int yaw[kViewCount] = {0, 30, 90, 0}, pitch[kViewCount] = {0, 20, 0, -90};
    float sy, cy, sp, cp;
    sin_cos(yaw[view], sy, cy);
    sin_cos(pitch[view], sp, cp);
    const float b[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    float r[3][3];
    for (int k = 0; k < 3; k++) {
        const float x = b[k][0], y = b[k][1], z = b[k][2];
        const float y1 = y * cp - z * sp, z1 = y * sp + z * cp;
        r[k][0] = x * cy + z1 * sy;
        r[k][1] = y1;
        r[k][2] = -x * sy + z1 * cy;
    }
    CrefView v{};
    const float c = (kEdge - 1) * 0.5f, sc = static_cast<float>(kEdge) / kWidth, h = (kWidth - 1) * 0.5f * sc;
    for (int i = 0; i < 3; i++) {
        v.du[i] = r[0][i] * sc;
        v.dv[i] = r[1][i] * sc;
        v.d[i] = r[2][i];
        v.o[i] = c - h * r[0][i] - h * r[1][i] - c * r[2][i];
    }
    return v;
}

void split(double value, float& hi, float& lo) {
    const volatile float rounded = static_cast<float>(value);
    hi = rounded;
    lo = static_cast<float>(value - static_cast<double>(rounded));
}

// The same rays for the kernels: ray (a, b) starts half a step before cref.c's sample 0, so sample k lies at
// start + (k + 1/2) d = cref.c's sample k.
VisibilityInputs kernel_inputs(bool wide, bool nearest, int view, const KernelConfig& config) {
    const CrefView c = cref_view(view);
    VisibilityInputs in;
    VhView v{};
    for (int i = 0; i < 3; ++i) {
        split(static_cast<double>(c.o[i]) - 0.5 * static_cast<double>(c.d[i]), v.origin[i], v.origin_lo[i]);
        split(c.du[i], v.axis_u[i], v.axis_u_lo[i]);
        split(c.dv[i], v.axis_v[i], v.axis_v_lo[i]);
        split(c.d[i], v.step[i], v.step_lo[i]);
    }
    in.views = {v};
    VhLaunch& l = in.launch;
    l.dims[0] = l.dims[1] = l.dims[2] = kEdge;
    l.value_lo = 0.0f;
    l.value_span = wide ? 65536.0f : 256.0f;  // bin = floor(value * 256 / span), cref.c's value * scale
    l.ert = 0.0f;
    l.fixed_scale = std::ldexp(1.0f, 44);
    l.width = l.height = kWidth;
    l.samples = kSamples;
    l.bins = l.entries = kBins;
    l.tf_rows = 1;
    l.tf_row_kind = VH_TF_SINGLE;
    l.bin_shift = 0;
    TfTable tf;
    tf.entries = kBins;
    for (float a : cref_tf()) tf.alpha.push_back(a);
    in.tf_pairs = corrected_tf_pairs(tf, 1.0);
    in.alpha_prefix = alpha_prefix_table(in.tf_pairs, kBins, 1, false, true);  // the class codes of the gate
    HistogramSettings settings;
    settings.bins = settings.tf_entries = kBins;
    settings.interpolation = nearest ? Interpolation::Nearest : Interpolation::Trilinear;
    in.class_table = value_class_table(cube(wide), settings, {0.0, l.value_span}, config);
    return in;
}

// variant 0: visibility.cl (the scalar kernel); 1: visibility_packet.cl as configured for CPU devices; 2: the packet
// kernel without hardware gathers; 3: packets of 16 x 1 rays; 4: packets of 8 x 2 rays; 5: a 16 x 16 tile per item;
// 6: the CPU configuration without the gate (KernelConfig::packet_gate_min_clear; cref.c's TF has no clear brick, so
// the CPU rule leaves it off); 7: with the gate whatever the share of clear bricks (cref.c's TF has no entry of
// opacity 0, so the host makes no class codes and 7 runs the march of 6; docs/performance.md has what the gate cost
// there when it was forced on).
KernelConfig variant_config(int variant) {
    KernelConfig config = default_kernel_config(runtime().info().type);
    config.packet_kernel = variant >= 1;
    config.packet_gather = variant != 2;
    if (variant == 3 || variant == 4) {
        config.packet_width = variant == 3 ? 16 : 8;
        config.packet_tile_width = 16;
        config.packet_tile_height = 4;
    }
    if (variant == 5) {
        config.packet_width = 16;
        config.packet_tile_width = config.packet_tile_height = 16;
    }
    if (variant == 6) config.packet_gate_min_clear = 2.0;
    if (variant == 7) config.packet_gate_min_clear = 0.0;
    return config;
}

// args: variant, u16, nearest, view (0 axis-z, 1 oblique, 2 axis-x, 3 axis-y)
void BM_Kernel(benchmark::State& state) {
    const bool wide = state.range(1), nearest = state.range(2);
    const int view = static_cast<int>(state.range(3));
    const KernelConfig config = variant_config(static_cast<int>(state.range(0)));
    const auto volume = device_cube(wide);
    const Interpolation interpolation = nearest ? Interpolation::Nearest : Interpolation::Trilinear;
    const VisibilityInputs in = kernel_inputs(wide, nearest, view, config);
    VisibilitySums sums = run_visibility_histogram(*volume, config, interpolation, in);  // warm-up: program build
    const double per_run = static_cast<double>(std::accumulate(sums.counts.begin(), sums.counts.end(), std::uint64_t{0}));
    double seconds = 0, samples = 0, cpu = 0;
    for (auto _ : state) {
        const double cpu0 = cpu_seconds();
        sums = run_visibility_histogram(*volume, config, interpolation, in);
        cpu += cpu_seconds() - cpu0;
        seconds += sums.kernel_ms / 1000.0;
        samples += per_run;
    }
    state.counters["Msamples/s"] = samples / seconds / 1e6;
    state.counters["Msamples/cpu_s"] = samples / cpu / 1e6;
    state.counters["samples"] = per_run;
}
BENCHMARK(BM_Kernel)
    ->ArgNames({"variant", "u16", "nearest", "view"})
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {0, 1}, {0, 1}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

// The sampling-only kernel of visibility.cl on the same rays (no classification, no histogram): a ceiling.
void BM_SamplingOnly(benchmark::State& state) {
    const bool nearest = state.range(0);
    const int view = static_cast<int>(state.range(1));
    const KernelConfig config = variant_config(0);
    const auto volume = device_cube(false);
    const Interpolation interpolation = nearest ? Interpolation::Nearest : Interpolation::Trilinear;
    const VisibilityInputs in = kernel_inputs(false, nearest, view, config);
    const VisibilitySums sums = run_visibility_histogram(*volume, config, interpolation, in);
    const double per_run = static_cast<double>(std::accumulate(sums.counts.begin(), sums.counts.end(), std::uint64_t{0}));
    run_sample_only(*volume, config, interpolation, in.views[0], in.launch);
    double seconds = 0, cpu = 0;
    for (auto _ : state) {
        const double cpu0 = cpu_seconds();
        seconds += run_sample_only(*volume, config, interpolation, in.views[0], in.launch) / 1000.0;
        cpu += cpu_seconds() - cpu0;
    }
    state.counters["Msamples/s"] = per_run * static_cast<double>(state.iterations()) / seconds / 1e6;
    state.counters["Msamples/cpu_s"] = per_run * static_cast<double>(state.iterations()) / cpu / 1e6;
}
BENCHMARK(BM_SamplingOnly)
    ->ArgNames({"nearest", "view"})
    ->ArgsProduct({{0, 1}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

#if VISHIST_HAVE_CREF
// cref.c's own march (OpenMP, all cores) on the same volume, rays and TF; samples per second as it counts them
// (inside [0, n-1]^3, the kernels count [-1/2, n-1/2]^3: 0.4% more on the oblique view).
void BM_Cref(benchmark::State& state) {
    const bool wide = state.range(0), nearest = state.range(1);
    const int view = static_cast<int>(state.range(2));
    const Volume& volume = cube(wide);
    const CrefView v = cref_view(view);
    const std::vector<float> tf = cref_tf();
    std::vector<long long> hist(kBins), counts(kBins);
    auto run = [&] {
        std::fill(hist.begin(), hist.end(), 0);
        std::fill(counts.begin(), counts.end(), 0);
        return cref_march(wide, !nearest, volume.data.data(), kEdge, kWidth, kSamples, v.o, v.du, v.dv, v.d, tf.data(),
                          hist.data(), counts.data());
    };
    run();
    double seconds = 0, samples = 0, cpu = 0;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        const double cpu0 = cpu_seconds();
        run();
        cpu += cpu_seconds() - cpu0;
        seconds += std::chrono::duration<double>(Clock::now() - t0).count();
        samples += static_cast<double>(std::accumulate(counts.begin(), counts.end(), 0LL));
    }
    state.counters["Msamples/s"] = samples / seconds / 1e6;
    state.counters["Msamples/cpu_s"] = samples / cpu / 1e6;
    state.counters["samples"] = samples / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Cref)
    ->ArgNames({"u16", "nearest", "view"})
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1, 2, 3}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);
#endif

}  // namespace

BENCHMARK_MAIN();

// Cost of one adjoint gradient against one cached evaluation, side by side in one run (docs/search.md): the
// engine's compute_many of one TF, the gradient path's forward sums, the adjoint launch, and value + gradient; and
// BM_Interleaved, which times them alternately in every iteration and reports medians of the per-iteration ratios
// (on a shared machine the load changes between benchmarks, not within one iteration).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "cl/cl_runtime.hpp"
#include "io/volume_reader.hpp"
#include "render/gradient.hpp"
#include "render/histogram_engine.hpp"

namespace {

using namespace vh;

struct Scene {
    ClRuntime runtime{bench::device_filter()};
    Volume volume;
    std::unique_ptr<HistogramEngine> engine;
    HistogramSettings settings;
    std::unique_ptr<HistogramGradient> gradient;
    TfTable tf;
    std::vector<double> weights;
    double runs = 0.0;  // runs of the view's cache
};

// engine at ray spacing `spacing`, view (0, 0), 32 bins, 256 entries; the run cache is built outside the timing.
Scene& scene(int spacing) {
    static std::unique_ptr<Scene> cached[4];
    auto& s = cached[spacing];
    if (s) return *s;
    s = std::make_unique<Scene>();
    s->volume = read_volume(bench::engine_path());
    s->engine = std::make_unique<HistogramEngine>(s->runtime, s->volume);
    s->settings.ray_spacing = spacing;
    s->tf.entries = s->settings.tf_entries;
    for (int i = 0; i < s->tf.entries; ++i) s->tf.alpha.push_back(0.1 * (i + 0.5) / s->tf.entries);
    s->gradient = std::make_unique<HistogramGradient>(*s->engine, s->settings, std::vector<View>{View{0, 0}});
    for (int b = 0; b < s->settings.bins; ++b) s->weights.push_back(std::sin(b + 1.0));
    s->engine->compute_many({s->tf}, s->settings, {0, 0});  // builds the engine's cache for this view
    s->runs = static_cast<double>(s->gradient->host_runs(0).runs.size());
    return *s;
}

void BM_CachedEvaluation(benchmark::State& state) {
    Scene& s = scene(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(s.engine->compute_many({s.tf}, s.settings, {0, 0}));
}
void BM_GradientForward(benchmark::State& state) {
    Scene& s = scene(static_cast<int>(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(s.gradient->evaluate(s.tf));
}
// The adjoint alone: per ray a forward sweep of T_r and one backward pass.
void BM_GradientAdjoint(benchmark::State& state) {
    Scene& s = scene(static_cast<int>(state.range(0)));
    s.gradient->evaluate(s.tf);
    for (auto _ : state) benchmark::DoNotOptimize(s.gradient->gradient_of_means(s.tf, {s.weights}));
}
// One call of the optimiser: forward sums, then the adjoint.
void BM_ValueAndGradient(benchmark::State& state) {
    Scene& s = scene(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        benchmark::DoNotOptimize(s.gradient->evaluate(s.tf));
        benchmark::DoNotOptimize(s.gradient->gradient_of_means(s.tf, {s.weights}));
    }
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

// Per iteration: a cached evaluation, the forward sums and the adjoint, each timed, in alternating order (odd
// iterations start with the gradient path). Counters: medians of the times (ms) and of the per-iteration ratios.
void BM_Interleaved(benchmark::State& state) {
    Scene& s = scene(static_cast<int>(state.range(0)));
    using Clock = std::chrono::steady_clock;
    auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    std::vector<double> cached, forward, adjoint, both_ratio, adjoint_ratio;
    std::array<std::vector<double>, 2> device;  // the launches and reads alone (HistogramGradient's timers)
    bool gradient_first = false;
    for (auto _ : state) {
        double c = 0.0, f = 0.0, a = 0.0;
        auto run_cached = [&] {
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize(s.engine->compute_many({s.tf}, s.settings, {0, 0}));
            c = ms(t0, Clock::now());
        };
        auto run_gradient = [&] {
            const auto t0 = Clock::now();
            benchmark::DoNotOptimize(s.gradient->evaluate(s.tf));
            const auto t1 = Clock::now();
            benchmark::DoNotOptimize(s.gradient->gradient_of_means(s.tf, {s.weights}));
            f = ms(t0, t1);
            a = ms(t1, Clock::now());
        };
        if (gradient_first) {
            run_gradient();
            run_cached();
        } else {
            run_cached();
            run_gradient();
        }
        gradient_first = !gradient_first;
        device[0].push_back(s.gradient->last_forward_ms());
        device[1].push_back(s.gradient->last_gradient_ms());
        cached.push_back(c);
        forward.push_back(f);
        adjoint.push_back(a);
        both_ratio.push_back((f + a) / c);
        adjoint_ratio.push_back(a / c);
    }
    state.counters["cached_ms"] = median(cached);
    state.counters["forward_ms"] = median(forward);
    state.counters["adjoint_ms"] = median(adjoint);
    state.counters["value_gradient_x"] = median(both_ratio);  // (forward + adjoint) / cached, median of iterations
    state.counters["adjoint_x"] = median(adjoint_ratio);
    state.counters["runs"] = s.runs;
    state.counters["forward_device_ms"] = median(device[0]);
    state.counters["adjoint_device_ms"] = median(device[1]);
}

}  // namespace

BENCHMARK(BM_Interleaved)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_CachedEvaluation)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_GradientForward)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_GradientAdjoint)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_ValueAndGradient)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

BENCHMARK_MAIN();

// Cost of one adjoint gradient against one cached evaluation, side by side in one run (docs/search.md): the
// engine's compute_many of one TF, the gradient path's forward sums, the adjoint launch, and value + gradient.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "cl/cl_runtime.hpp"
#include "io/volume_reader.hpp"
#include "render/gradient.hpp"
#include "render/histogram_engine.hpp"

namespace {

using namespace vh;

struct Scene {
    ClRuntime runtime;
    Volume volume;
    std::unique_ptr<HistogramEngine> engine;
    HistogramSettings settings;
    std::unique_ptr<HistogramGradient> gradient;
    TfTable tf;
    std::vector<double> weights;
};

// engine at ray spacing `spacing`, view (0, 0), 32 bins, 256 entries; the run cache is built outside the timing.
Scene& scene(int spacing) {
    static std::unique_ptr<Scene> cached[4];
    auto& s = cached[spacing];
    if (s) return *s;
    s = std::make_unique<Scene>();
    s->volume = read_volume(std::string(VISHIST_SHARED_DATA) + "/engine/engine.nhdr");
    s->engine = std::make_unique<HistogramEngine>(s->runtime, s->volume);
    s->settings.ray_spacing = spacing;
    s->tf.entries = s->settings.tf_entries;
    for (int i = 0; i < s->tf.entries; ++i) s->tf.alpha.push_back(0.1 * (i + 0.5) / s->tf.entries);
    s->gradient = std::make_unique<HistogramGradient>(*s->engine, s->settings, std::vector<View>{View{0, 0}});
    for (int b = 0; b < s->settings.bins; ++b) s->weights.push_back(std::sin(b + 1.0));
    s->engine->compute_many({s->tf}, s->settings, {0, 0});  // builds the engine's cache for this view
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
// The adjoint alone: one backward pass per ray over the T_r stored by the forward pass of the same TF.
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

}  // namespace

BENCHMARK(BM_CachedEvaluation)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_GradientForward)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_GradientAdjoint)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_ValueAndGradient)->ArgName("ray_spacing")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

BENCHMARK_MAIN();

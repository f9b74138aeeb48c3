// What splitting launches into chunks (KernelConfig::chunk_samples, for progress and Ctrl-C) costs against one
// launch, and the GPU configuration (8 x 8 work-groups, local atomics) against the CPU one on this device; measured
// side by side in one run (docs/performance.md, "Chunked launches").
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "bench_support.hpp"
#include "cl/cl_runtime.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "render/view_geometry.hpp"

namespace {

using namespace vh;
using bench::bench_tf;
using bench::engine_volume;
using bench::runtime;

// args: scene (0: one oblique view at ray spacing 0.5, ~100 M samples, split into row chunks; 1: 72 views at ray
// spacing 2, ~6 M samples each, split into chunks of whole views), chunking (0: one launch, 1: the default chunks;
// the counter `launches` says how many), configuration (0 CPU, 1 GPU).
void BM_ChunkedHistogram(benchmark::State& state) {
    const Volume& volume = engine_volume();
    HistogramSettings settings;
    settings.ray_spacing = state.range(0) ? 2.0 : 0.5;
    const std::vector<View> views = state.range(0) ? view_sweep(72, 10.0) : std::vector<View>{{37, 23}};
    KernelConfig config = default_kernel_config(state.range(2) ? "GPU" : "CPU");
    if (state.range(1) == 0) config.chunk_samples = std::uint64_t{1} << 50;
    HistogramEngine engine(runtime(), volume, config);
    const TfTable tf = bench_tf(settings.tf_entries);
    engine.compute(tf, settings, views);  // warm-up: program build and first touch
    double samples = 0, seconds = 0;
    for (auto _ : state) {
        engine.compute(tf, settings, views);
        samples += static_cast<double>(engine.last_timing().samples);
        seconds += engine.last_timing().kernel_ms / 1000.0;
    }
    state.counters["Msamples/s"] = samples / seconds / 1e6;
    state.counters["launches"] = engine.last_timing().launches;
    state.SetLabel(runtime().info().name);
}
BENCHMARK(BM_ChunkedHistogram)
    ->ArgNames({"sweep", "chunked", "gpu_config"})
    ->ArgsProduct({{0, 1}, {0, 1}, {0}})
    ->Args({0, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();

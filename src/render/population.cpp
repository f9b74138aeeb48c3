// The evaluate_population launch of kernels/population.cl: per class and TF, the step-corrected tables it reads.
#include "render/population.hpp"

#include <chrono>
#include <cmath>

#include "cl/kernel_launch.hpp"
#include "render/cpu_reference.hpp"
#include "vh_types.h"

namespace vh {

PopulationSums run_population(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                              const std::vector<TfTable>& tfs, std::size_t first, std::size_t count) {
    ClRuntime& runtime = volume.runtime();
    const HistogramSettings& settings = cache.settings;
    PopulationSums out;
    out.lanes = population_padded(config, count);
    const std::size_t lanes = out.lanes;
    const std::size_t classes = static_cast<std::size_t>(cache.partition.classes);
    const std::size_t bins = static_cast<std::size_t>(settings.bins);
    std::vector<double> alpha(classes * lanes, 0.0), keep(classes * lanes, 1.0), log_keep(classes * lanes, 0.0);
    for (std::size_t p = 0; p < count; ++p) {
        const TfTable& tf = tfs[first + p];
        for (std::size_t c = 0; c < classes; ++c) {
            const double a = tf.alpha[cache.partition.class_entry[c]];
            const double log_through = a >= 1.0 ? -INFINITY : settings.step * std::log1p(-a);
            alpha[c * lanes + p] = corrected_opacity(a, settings.step);
            keep[c * lanes + p] = std::exp(log_through);
            log_keep[c * lanes + p] = log_through;
        }
    }
    const auto t_kernel = std::chrono::steady_clock::now();
    const cl::Program program =
        runtime.program("population.cl", population_build_options(volume.volume(), settings.interpolation, config));
    VhPopulationLaunch launch{};
    launch.rays = static_cast<vh_int>(cache.info.rays);
    launch.lanes_total = static_cast<vh_int>(lanes);
    launch.bins = static_cast<vh_int>(bins);
    launch.fixed_scale = static_cast<vh_float>(cache.fixed_scale);
    const cl::Buffer alpha_buffer = input_buffer(runtime, alpha, "population alpha");
    const cl::Buffer keep_buffer = input_buffer(runtime, keep, "population keep");
    const cl::Buffer log_buffer = input_buffer(runtime, log_keep, "population log keep");
    const cl::Buffer sum_buffer = zeroed_buffer(runtime, bins * lanes * sizeof(cl_ulong), "population sums");
    const cl::Buffer opacity_buffer = zeroed_buffer(runtime, lanes * sizeof(cl_ulong), "population opacity");
    KernelLaunch(runtime, program, "evaluate_population")
        .args(cache.runs, cache.offsets, alpha_buffer, keep_buffer, log_buffer, cache.class_bin_buffer, launch,
              sum_buffer, opacity_buffer, LocalMemory{page_padded(bins * lanes * sizeof(cl_ulong))},
              LocalMemory{page_padded(lanes * sizeof(cl_ulong))})
        .run(population_range(config, cache.info.rays));
    out.sums = read_buffer<std::uint64_t>(runtime, sum_buffer, bins * lanes, "population sums");
    out.opacity = read_buffer<std::uint64_t>(runtime, opacity_buffer, lanes, "population opacity");
    out.kernel_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_kernel).count();
    return out;
}

}  // namespace vh

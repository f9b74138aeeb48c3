// The evaluate_population launch of kernels/population.cl: per class and TF, the step-corrected tables it reads.
#include "render/population.hpp"

#include <chrono>
#include <cmath>

#include "cl/kernel_launch.hpp"
#include "render/cpu_reference.hpp"
#include "vh_types.h"

namespace vh {

namespace {

// The per-class, per-TF tables the population kernels read (classes x lanes, padding lanes clear).
struct PopulationTables {
    std::vector<double> alpha, keep, log_keep;
};
PopulationTables population_tables(const RunCache& cache, const std::vector<TfTable>& tfs, std::size_t first,
                                   std::size_t count, std::size_t lanes) {
    const HistogramSettings& settings = cache.settings;
    const std::size_t classes = static_cast<std::size_t>(cache.partition.classes);
    PopulationTables t{std::vector<double>(classes * lanes, 0.0), std::vector<double>(classes * lanes, 1.0),
                       std::vector<double>(classes * lanes, 0.0)};
    for (std::size_t p = 0; p < count; ++p) {
        const TfTable& tf = tfs[first + p];
        for (std::size_t c = 0; c < classes; ++c) {
            const double a = tf.alpha[cache.partition.class_entry[c]];
            const double log_through = a >= 1.0 ? -INFINITY : settings.step * std::log1p(-a);
            t.alpha[c * lanes + p] = corrected_opacity(a, settings.step);
            t.keep[c * lanes + p] = std::exp(log_through);
            t.log_keep[c * lanes + p] = log_through;
        }
    }
    return t;
}

}  // namespace

PopulationSums run_population(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                              const std::vector<TfTable>& tfs, std::size_t first, std::size_t count) {
    ClRuntime& runtime = volume.runtime();
    const HistogramSettings& settings = cache.settings;
    PopulationSums out;
    out.lanes = population_padded(config, count);
    const std::size_t lanes = out.lanes;
    const std::size_t bins = static_cast<std::size_t>(settings.bins);
    PopulationTables tables = population_tables(cache, tfs, first, count, lanes);
    std::vector<double>&alpha = tables.alpha, &keep = tables.keep, &log_keep = tables.log_keep;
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

PopulationSums run_population_views(const DeviceVolume& volume, const KernelConfig& config,
                                    const MultiViewRunCache& cache, const std::vector<TfTable>& tfs,
                                    std::size_t first, std::size_t count) {
    ClRuntime& runtime = volume.runtime();
    const RunCache& view0 = *cache.caches.front();
    const HistogramSettings& settings = view0.settings;
    const std::size_t views = cache.caches.size();
    PopulationSums out;
    out.lanes = population_padded(config, count);
    const std::size_t lanes = out.lanes;
    const std::size_t bins = static_cast<std::size_t>(settings.bins);
    // The classes depend on the settings only, so every view reads the same tables.
    const PopulationTables tables = population_tables(view0, tfs, first, count, lanes);
    const auto t_kernel = std::chrono::steady_clock::now();
    const cl::Program program =
        runtime.program("population.cl", population_build_options(volume.volume(), settings.interpolation, config));
    VhPopulationViewsLaunch launch{};
    launch.views = static_cast<vh_int>(views);
    launch.lanes_total = static_cast<vh_int>(lanes);
    launch.bins = static_cast<vh_int>(bins);
    const cl::Buffer alpha_buffer = input_buffer(runtime, tables.alpha, "population alpha");
    const cl::Buffer keep_buffer = input_buffer(runtime, tables.keep, "population keep");
    const cl::Buffer log_buffer = input_buffer(runtime, tables.log_keep, "population log keep");
    const cl::Buffer sum_buffer = zeroed_buffer(runtime, views * bins * lanes * sizeof(cl_ulong), "population sums");
    const cl::Buffer opacity_buffer = zeroed_buffer(runtime, views * lanes * sizeof(cl_ulong), "population opacity");
    LaunchRange range;
    range.global[0] = static_cast<std::size_t>(cache.first_item.back());
    if (range.global[0] > 0)
        KernelLaunch(runtime, program, "evaluate_population_views")
            .args(cache.runs, cache.offsets, cache.first_ray_buffer, cache.first_item_buffer, cache.fixed_scale_buffer,
                  alpha_buffer, keep_buffer, log_buffer, view0.class_bin_buffer, launch, sum_buffer, opacity_buffer,
                  LocalMemory{page_padded(bins * lanes * sizeof(cl_ulong))},
                  LocalMemory{page_padded(lanes * sizeof(cl_ulong))})
            .run(range);
    out.sums = read_buffer<std::uint64_t>(runtime, sum_buffer, views * bins * lanes, "population sums");
    out.opacity = read_buffer<std::uint64_t>(runtime, opacity_buffer, views * lanes, "population opacity");
    out.kernel_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_kernel).count();
    return out;
}

}  // namespace vh

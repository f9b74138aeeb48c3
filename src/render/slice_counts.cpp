// Per-slice in-interval sample counts: kernels/slice_counts.cl (one work-item per ray) and its CPU reference.
#include "render/slice_counts.hpp"

#include <algorithm>
#include <cmath>

#include "cl/kernel_launch.hpp"
#include "render/cpu_reference.hpp"
#include "render/view_geometry.hpp"
#include "render/kernel_view.hpp"
#include "vh_types.h"

namespace vh {

std::vector<std::uint64_t> slice_counts(const DeviceVolume& device_volume, const KernelConfig& config,
                                        const HistogramSettings& settings, const View& view, const Interval& interval,
                                        bool double_positions) {
    ClRuntime& runtime = device_volume.runtime();
    const Volume& volume = device_volume.volume();
    validate(settings);
    validate(interval);
    const ViewGeometry g = make_view_geometry(volume, view, settings.step, settings.ray_spacing);
    const std::vector<int> bins = interval_bins(settings.bins, interval);
    if (!runtime.info().fp64) double_positions = false;

    VhSliceLaunch launch{};
    launch.grid = sampling_launch(volume, g, settings, device_volume.value_range(settings.range), 0.0);
    launch.bin_lo = bins.front();
    launch.bin_hi = bins.back();

    const std::size_t samples = static_cast<std::size_t>(g.samples_per_ray);
    // Local counters when K of them fit in half the local memory; global atomics otherwise.
    const bool local_counts = samples * sizeof(cl_uint) <= runtime.info().local_memory / 2;
    const cl::Program program = runtime.program(
        "slice_counts.cl", slice_counts_build_options(volume, settings.interpolation, double_positions, local_counts));
    const cl::Buffer view_buffer = input_value(runtime, kernel_view(g, volume, 0), "view");
    const cl::Buffer count_buffer = zeroed_buffer(runtime, samples * sizeof(cl_ulong), "slice counts");
    KernelLaunch(runtime, program, "slice_counts")
        .args(device_volume.buffer(), view_buffer, launch, count_buffer,
              LocalMemory{local_counts ? samples * sizeof(cl_uint) : sizeof(cl_uint)})
        .run(image_range(config, g.width, g.height));
    return read_buffer<std::uint64_t>(runtime, count_buffer, samples, "slice counts");
}

std::vector<std::uint64_t> slice_counts(HistogramEngine& engine, const HistogramSettings& settings, const View& view,
                                        const Interval& interval, bool double_positions) {
    return slice_counts(*engine.device_volume(), engine.config(), settings, view, interval, double_positions);
}

std::vector<std::uint64_t> reference_slice_counts(const Volume& volume, const HistogramSettings& settings,
                                                  const View& view, const Interval& interval) {
    validate(settings);
    validate(interval);
    const ViewGeometry g = make_view_geometry(volume, view, settings.step, settings.ray_spacing);
    const std::vector<int> bins = interval_bins(settings.bins, interval);
    const auto [lo, hi] = value_range(volume, settings);
    std::vector<std::uint64_t> counts(static_cast<std::size_t>(g.samples_per_ray), 0);
    for (int b = 0; b < g.height; ++b)
        for (int a = 0; a < g.width; ++a)
            for (int k = 0; k < g.samples_per_ray; ++k) {
                const glm::dvec3 p = g.sample_position(a, b, k);
                if (!g.inside_box(p)) continue;
                const double f = reference_sample(volume, p.x, p.y, p.z, settings.interpolation);
                const double t = hi > lo ? (f - lo) * settings.bins / (hi - lo) : 0.0;
                const int bin = std::clamp(static_cast<int>(std::floor(t)), 0, settings.bins - 1);
                if (bin >= bins.front() && bin <= bins.back()) ++counts[static_cast<std::size_t>(k)];
            }
    return counts;
}

}  // namespace vh

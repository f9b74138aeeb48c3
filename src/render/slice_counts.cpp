// Per-slice in-interval sample counts: kernels/slice_counts.cl (one work-item per ray) and its CPU reference.
#include "search/slice_counts.hpp"

#include <algorithm>
#include <cmath>

#include "cl/cl_error.hpp"
#include "render/cpu_reference.hpp"
#include "render/view_geometry.hpp"
#include "render/kernel_view.hpp"
#include "vh_types.h"

namespace vh {

std::vector<std::uint64_t> slice_counts(HistogramEngine& engine, const HistogramSettings& settings, const View& view,
                                        const Interval& interval, bool double_positions) {
    ClRuntime& runtime = engine.runtime();
    const Volume& volume = engine.volume();
    validate(settings);
    validate(interval);
    const ViewGeometry g = make_view_geometry(volume, view, settings.step, settings.ray_spacing);
    const std::vector<int> bins = interval_bins(settings.bins, interval);
    const int bin_lo = bins.front(), bin_hi = bins.back();
    if (!runtime.info().fp64) double_positions = false;

    VhView vp = kernel_view(g, volume, 0);
    const auto [lo, hi] = engine.value_range(settings);
    VhLaunch launch{};
    for (int a = 0; a < 3; ++a) launch.dims[a] = static_cast<vh_int>(volume.dims[a]);
    launch.value_lo = static_cast<float>(lo);
    launch.value_span = static_cast<float>(hi - lo);
    launch.width = g.width;
    launch.height = g.height;
    launch.samples = g.samples_per_ray;
    launch.bins = settings.bins;
    launch.entries = settings.tf_entries;

    const std::size_t samples = static_cast<std::size_t>(g.samples_per_ray);
    // Local counters when K of them fit in half the local memory; global atomics otherwise.
    const bool local_counts = samples * sizeof(cl_uint) <= runtime.info().local_memory / 2;
    const std::string options = sampling_build_options(volume, settings.interpolation, double_positions) +
                                " -DVH_LOCAL_COUNTS=" + (local_counts ? "1" : "0");
    cl::Program program = runtime.program("slice_counts.cl", options);
    std::vector<cl_ulong> counts(samples, 0);
    cl_call(runtime, "slice_counts", [&] {
        cl::Buffer view_buffer(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(VhView), &vp);
        cl::Buffer count_buffer(runtime.context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR,
                                samples * sizeof(cl_ulong), counts.data());
        cl::Kernel kernel(program, "slice_counts");
        int arg = 0;
        kernel.setArg(arg++, engine.volume_buffer());
        kernel.setArg(arg++, view_buffer);
        kernel.setArg(arg++, sizeof(VhLaunch), &launch);
        kernel.setArg(arg++, static_cast<cl_int>(bin_lo));
        kernel.setArg(arg++, static_cast<cl_int>(bin_hi));
        kernel.setArg(arg++, count_buffer);
        kernel.setArg(arg++, cl::Local(local_counts ? samples * sizeof(cl_uint) : sizeof(cl_uint)));
        const int group = 8;
        runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange,
                                             cl::NDRange(round_up(g.width, group), round_up(g.height, group)),
                                             cl::NDRange(group, group));
        runtime.queue().enqueueReadBuffer(count_buffer, CL_TRUE, 0, samples * sizeof(cl_ulong), counts.data());
    });
    return std::vector<std::uint64_t>(counts.begin(), counts.end());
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

// Building the per-view run cache on the device: count the runs of each ray, prefix-sum them, write them.
#include "render/run_cache.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cl/kernel_launch.hpp"
#include "core/error.hpp"
#include "render/kernel_view.hpp"

namespace vh {

ClassPartition class_partition(int entries, int bins) {
    const std::int64_t n = entries, b = bins;
    ClassPartition p;
    p.class_base.resize(n);
    p.bin_low.resize(n);
    p.bin_high.resize(n);
    for (std::int64_t e = 0; e < n; ++e) {
        p.bin_low[e] = static_cast<int>(e * b / n);
        p.bin_high[e] = static_cast<int>(((e + 1) * b + n - 1) / n - 1);
        p.class_base[e] = p.classes;
        for (int bin = p.bin_low[e]; bin <= p.bin_high[e]; ++bin) {
            p.class_bin.push_back(bin);
            p.class_entry.push_back(static_cast<int>(e));
        }
        p.classes += p.bin_high[e] - p.bin_low[e] + 1;
    }
    return p;
}

bool RunCache::matches(const HistogramSettings& s, const View& v, std::pair<double, double> r) const {
    return v.yaw == view.yaw && v.pitch == view.pitch && s.bins == settings.bins &&
           s.tf_entries == settings.tf_entries && s.step == settings.step && s.ray_spacing == settings.ray_spacing &&
           s.interpolation == settings.interpolation && r == range;
}

std::shared_ptr<const RunCache> build_run_cache(const DeviceVolume& volume, const KernelConfig& config,
                                                const HistogramSettings& settings, const View& view,
                                                std::pair<double, double> range) {
    const auto t0 = std::chrono::steady_clock::now();
    ClRuntime& runtime = volume.runtime();
    auto cache = std::make_shared<RunCache>();
    cache->view = view;
    cache->settings = settings;
    cache->range = range;
    cache->geometry = make_view_geometry(volume.volume(), view, settings.step, settings.ray_spacing);
    const ViewGeometry& g = cache->geometry;
    cache->fixed_scale = std::ldexp(1.0, fixed_bits_for(g, config.max_fixed_bits));
    cache->partition = class_partition(settings.tf_entries, settings.bins);
    const ClassPartition& part = cache->partition;

    const VhView vp = kernel_view(g, volume.volume(), 0);
    const VhLaunch launch = sampling_launch(volume.volume(), g, settings, range, cache->fixed_scale);
    const std::size_t rays = static_cast<std::size_t>(g.width) * g.height;
    const cl::Program program =
        runtime.program("run_cache.cl", run_cache_build_options(volume.volume(), settings.interpolation, config));
    const LaunchRange tiles = run_cache_range(config, g.width, g.height);

    const cl::Buffer view_buffer = input_value(runtime, vp, "view");
    const cl::Buffer base = input_buffer(runtime, part.class_base, "class base");
    const cl::Buffer low = input_buffer(runtime, part.bin_low, "bin low");
    const cl::Buffer high = input_buffer(runtime, part.bin_high, "bin high");
    cache->class_bin_buffer = input_buffer(runtime, part.class_bin, "class bins");
    const cl::Buffer totals = output_buffer(runtime, rays * sizeof(cl_uint), "runs per ray");
    const cl::Buffer count_buffer = zeroed_buffer(runtime, settings.bins * sizeof(cl_ulong), "sample counts");
    KernelLaunch(runtime, program, "count_runs")
        .args(volume.buffer(), view_buffer, launch, base, low, high, cache->class_bin_buffer, totals, count_buffer,
              LocalMemory{page_padded(settings.bins * sizeof(cl_uint))})
        .run(tiles);
    const std::vector<cl_uint> per_ray = read_buffer<cl_uint>(runtime, totals, rays, "runs per ray");
    cache->counts = read_buffer<std::uint64_t>(runtime, count_buffer, settings.bins, "sample counts");

    std::vector<cl_ulong> offsets(rays + 1, 0);
    for (std::size_t r = 0; r < rays; ++r) offsets[r + 1] = offsets[r] + per_ray[r];
    cache->info.runs = offsets[rays];
    if (cache->info.runs * sizeof(cl_uint) > kMaxRunCacheBytes)
        throw Error("the run cache of this view would need " + std::to_string(cache->info.runs * 4 >> 20) + " MiB");
    cache->offsets = input_buffer(runtime, offsets, "run offsets");
    cache->runs = output_buffer(runtime, std::max<std::uint64_t>(1, cache->info.runs) * sizeof(cl_uint), "runs");
    KernelLaunch(runtime, program, "write_runs")
        .args(volume.buffer(), view_buffer, launch, base, low, high, cache->offsets, cache->runs)
        .run(tiles);

    cache->info.rays = rays;
    cache->info.classes = part.classes;
    for (auto c : cache->counts) cache->info.samples += c;
    cache->info.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return cache;
}

}  // namespace vh

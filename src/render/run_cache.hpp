// The per-view run cache (kernels/run_cache.cl): each ray's runs of equal (TF entry, bin) class at one view, built
// once by sampling, then read by every TF-only kernel at that view (population.cl, and the next ones).
#pragma once
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "render/device_volume.hpp"
#include "render/view_geometry.hpp"

namespace vh {

// Classes: the cells of the merged partition of [0,1] by the N TF entries and the B bins (exact integer arithmetic).
// Entry e covers bins bin_low[e]..bin_high[e]; its classes are class_base[e] + (bin - bin_low[e]).
struct ClassPartition {
    int classes = 0;
    std::vector<int> class_base, bin_low, bin_high;  // per entry
    std::vector<int> class_bin, class_entry;          // per class
};
ClassPartition class_partition(int entries, int bins);

// How a cache was built (for benches and docs).
struct RunCacheInfo {
    std::uint64_t rays = 0, runs = 0, samples = 0;
    int classes = 0;
    double build_ms = 0.0;
};

// What a kernel over the cache reads. On the device: `runs` (class << 16 | length, per ray from offsets[ray] to
// offsets[ray + 1]), `offsets` (rays + 1 ulongs) and `class_bin_buffer` (the bin of each class). On the host: the
// partition, the per-bin sample counts (TF-independent) and the fixed-point scale of the accumulators.
struct RunCache {
    View view;
    HistogramSettings settings;
    std::pair<double, double> range;
    ViewGeometry geometry;
    double fixed_scale = 1.0;
    ClassPartition partition;
    cl::Buffer runs, offsets, class_bin_buffer;
    std::vector<std::uint64_t> counts;
    RunCacheInfo info;

    // Whether the cache holds the runs of `view` for these TF-independent settings and value range.
    bool matches(const HistogramSettings& settings, const View& view, std::pair<double, double> range) const;
};

// The most bytes of runs one view's cache may hold.
inline constexpr std::uint64_t kMaxRunCacheBytes = std::uint64_t{1} << 30;

// Builds the cache of `view` with two launches (count_runs, write_runs); throws Error when the runs would exceed
// kMaxRunCacheBytes.
std::shared_ptr<const RunCache> build_run_cache(const DeviceVolume& volume, const KernelConfig& config,
                                                const HistogramSettings& settings, const View& view,
                                                std::pair<double, double> range);

// Several views' run caches in one set of device buffers (compute_many_views): runs and offsets concatenated view
// after view, view v owning rays first_ray[v] .. first_ray[v+1]-1 and population work-items first_item[v] ..
// first_item[v+1]-1 (kernels/population.cl, evaluate_population_views), with its own fixed-point scale.
struct MultiViewRunCache {
    std::vector<std::shared_ptr<const RunCache>> caches;  // one per view: counts, partition, fixed scale
    std::vector<int> first_ray, first_item;                // views + 1 each
    std::vector<double> fixed_scale;                      // per view
    cl::Buffer runs, offsets, first_ray_buffer, first_item_buffer, fixed_scale_buffer;

    bool matches(const HistogramSettings& settings, const std::vector<View>& views,
                 std::pair<double, double> range) const;
};

// Concatenates the caches (device-to-device copies of the runs; offsets shifted on the host). Throws Error past
// kMaxRunCacheBytes in all or 2^31 rays.
std::shared_ptr<const MultiViewRunCache> concatenate_run_caches(const DeviceVolume& volume, const KernelConfig& config,
                                                                std::vector<std::shared_ptr<const RunCache>> caches);

}  // namespace vh

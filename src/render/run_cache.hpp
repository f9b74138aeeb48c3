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

}  // namespace vh

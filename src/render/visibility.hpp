// Host side of kernels/visibility.cl: one visibility_histogram launch over many views, and sample_only.
#pragma once
#include <cstdint>
#include <vector>

#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "core/progress.hpp"
#include "render/device_volume.hpp"
#include "vh_types.h"

namespace vh {

// What one launch reads beside the volume.
struct VisibilityInputs {
    std::vector<VhView> views;
    VhLaunch launch{};
    std::vector<double> tf_pairs;             // corrected_tf_pairs of the table (all rows)
    std::vector<std::uint16_t> class_table;   // value_class_table
    std::vector<std::int32_t> alpha_prefix;   // alpha_prefix_table (read by the adaptive march)
    // The counts are known (HistogramEngine's count cache): the adaptive march makes the sums alone (VH_SUMS_ONLY),
    // skipping clear bricks and stopping rays at T = 0; `counts` of the result are then not filled.
    bool sums_only = false;
};

// What it writes, fixed point (scale launch.fixed_scale): views x bins sums and counts, views x VH_EXTRA_COUNT.
struct VisibilitySums {
    std::vector<std::uint64_t> sums, counts, extras;
    double upload_ms = 0.0, kernel_ms = 0.0, readback_ms = 0.0;
    int launches = 0;  // the chunks the work was split into (KernelConfig::chunk_samples)
};

// Launched in chunks (launch_chunks); `progress` (may be null) hears rays done of views x width x height after each.
VisibilitySums run_visibility_histogram(const DeviceVolume& volume, const KernelConfig& config,
                                        Interpolation interpolation, const VisibilityInputs& inputs,
                                        ProgressSink* progress = nullptr);

// The share of bricks (over all TF rows) that no TF entry with opacity > 0 meets (kernel brick_class_codes): what
// the sums-only march skips outright.
double clear_brick_share(const DeviceVolume& volume, const KernelConfig& config, Interpolation interpolation,
                         const VisibilityInputs& inputs);

// The same rays and sampling with no histogram (a benchmark ceiling); milliseconds of the kernel.
double run_sample_only(const DeviceVolume& volume, const KernelConfig& config, Interpolation interpolation,
                       const VhView& view, const VhLaunch& launch);

// Per TF row (a single union row for per-slice tables), entries + 1 counts: element e is the number of entries below
// e whose corrected opacity is > 0 in the accumulation precision, so a brick meeting entries lo..hi is transparent
// when prefix[hi + 1] == prefix[lo]. `tf_pairs` as corrected_tf_pairs.
std::vector<std::int32_t> alpha_prefix_table(const std::vector<double>& tf_pairs, int entries, int rows,
                                             bool per_slice, bool double_precision);

// Pairs (entry, bin) per voxel value for the VH_CLASS_LUT kernels, classified as the reference does; a two-element
// placeholder when the launch does not use the table.
std::vector<std::uint16_t> value_class_table(const Volume& volume, const HistogramSettings& settings,
                                             std::pair<double, double> range, const KernelConfig& config);

}  // namespace vh

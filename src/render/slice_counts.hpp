// Per-slice counts of the samples whose bin meets an interval (for the depth heuristic): OpenCL and CPU reference.
#pragma once
#include <cstdint>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "render/device_volume.hpp"
#include "render/histogram_engine.hpp"
#include "cl/kernel_config.hpp"
#include "core/volume.hpp"
#include "core/histogram_types.hpp"
#include "core/interval.hpp"

namespace vh {

// n[k], k = 0 .. K-1: the samples of slice k over all rays of `view` whose bin (docs/semantics.md, Classification) meets `interval`.
// Sum over k equals the histogram counts C_b summed over interval_bins(settings.bins, interval).
// `double_positions` follows KernelConfig::double_accumulation (ray positions in double, as the visibility kernel).
// Runs on the device volume's device with its cached value range, one ray per work-item (config.image_group).
std::vector<std::uint64_t> slice_counts(const DeviceVolume& volume, const KernelConfig& config,
                                        const HistogramSettings& settings, const View& view, const Interval& interval,
                                        bool double_positions = true);
// The same on the engine's device volume and configuration.
std::vector<std::uint64_t> slice_counts(HistogramEngine& engine, const HistogramSettings& settings, const View& view,
                                        const Interval& interval, bool double_positions = true);

// The same, sample by sample in double on the CPU (the oracle of the kernel's tests).
std::vector<std::uint64_t> reference_slice_counts(const Volume& volume, const HistogramSettings& settings,
                                                  const View& view, const Interval& interval);

}  // namespace vh

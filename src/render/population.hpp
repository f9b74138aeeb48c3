// Host side of kernels/population.cl: many TFs (a GA population) evaluated over one view's run cache in one launch.
#pragma once
#include <cstdint>
#include <vector>

#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "core/tf_table.hpp"
#include "render/device_volume.hpp"
#include "render/run_cache.hpp"

namespace vh {

struct PopulationSums {
    std::vector<std::uint64_t> sums;     // bins x lanes, fixed point (cache.fixed_scale)
    std::vector<std::uint64_t> opacity;  // lanes
    std::size_t lanes = 0;               // the count padded to whole SIMD vectors
    double kernel_ms = 0.0;
};

// Evaluates tfs[first .. first + count) (count <= population_per_launch) over `cache`.
PopulationSums run_population(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                              const std::vector<TfTable>& tfs, std::size_t first, std::size_t count);

}  // namespace vh

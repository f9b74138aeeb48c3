// Host side of kernels/single_tf.cl: one TF at one view over a compacted copy of the view's run cache.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "cl/kernel_config.hpp"
#include "core/tf_table.hpp"
#include "render/device_volume.hpp"
#include "render/population.hpp"
#include "render/run_cache.hpp"

namespace vh {

// The run cache with each run replaced by the 16-bit id of its (class, length) pair (TF-independent, built once per
// view from the cache). On the device: `runs` (ushort per run, the cache's offsets), `pair_key` (class << 16 |
// length per pair), `pair_bin` (ushort bin per pair).
struct SingleTfCache {
    const RunCache* source = nullptr;  // the cache it was compacted from (identity check)
    std::uint64_t pairs = 0;
    cl::Buffer runs, pair_key, pair_bin;
    cl::Buffer factor;  // pairs x double2, rewritten per TF
    // Rewritten per TF and kept, so that a call allocates no device memory: the per-class tables of the TF (alpha,
    // keep, log keep) and the sums (bins, then the opacity sum).
    cl::Buffer alpha, keep, log_keep, sums;
    std::uint64_t bytes = 0;  // device bytes of its own
    double build_ms = 0.0;
};

// Whether `cache` can be compacted: at most 65536 distinct pairs (ids are 16 bits).
// Returns nullptr when it cannot (the population path then serves one TF too).
std::shared_ptr<const SingleTfCache> compact_run_cache(const DeviceVolume& volume, const RunCache& cache);

// Sums of one TF over `compact` (lanes = 1): bit for bit the sums run_population gives for that TF.
PopulationSums run_single_tf(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                             const SingleTfCache& compact, const TfTable& tf);

}  // namespace vh

// Host side of kernels/single_tf.cl: one TF at one view over a compacted copy of the view's run cache.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cl/kernel_config.hpp"
#include "core/tf_table.hpp"
#include "render/device_volume.hpp"
#include "render/population.hpp"
#include "render/run_cache.hpp"

namespace vh {

// How the compacted runs are laid out for the walk (kernels/single_tf.cl): the rays in groups walked in lockstep
// (render/ray_groups.hpp, single_tf_groups; the default), or one ray after the other in the cache's order
// (single_tf_walk, kept to be measured and tested against).
enum class SingleTfLayout { RayGroups, PerRay };

// The run cache with each run replaced by the 16-bit id of its (class, length) pair (TF-independent, built once per
// view from the cache). On the device: `runs` (ushort per run: in groups' order with the no-op pair id `pairs` as
// padding for RayGroups, the cache's order for PerRay), `pair_key` (class << 16 | length per pair), `pair_bin`
// (ushort bin per pair, and the no-op pair's), for RayGroups `groups` (start, rows per group) and `item_first`.
struct SingleTfCache {
    const RunCache* source = nullptr;  // the cache it was compacted from (identity check)
    SingleTfLayout layout = SingleTfLayout::RayGroups;
    std::uint64_t pairs = 0;
    cl::Buffer runs, pair_key, pair_bin;
    cl::Buffer groups, item_first;      // RayGroups only
    std::uint64_t items = 0;            // RayGroups: work-items of the walk
    std::uint64_t walked_runs = 0;      // runs in `runs` (RayGroups: with the padding)
    cl::Buffer factor;  // pairs (+ the no-op pair, (1, 0), for RayGroups) x double2, rewritten per TF
    // Rewritten per TF and kept, so that a call allocates no device memory: the per-class tables of the TF (alpha,
    // keep, log keep) and the sums (bins, then the opacity sum).
    cl::Buffer alpha, keep, log_keep, sums;
    std::uint64_t bytes = 0;  // device bytes of its own
    double build_ms = 0.0;
};

// Whether `cache` can be compacted: at most 65536 distinct pairs (ids are 16 bits; 65535 for RayGroups, which needs
// one more id for its padding). Returns nullptr when it cannot (the population path then serves one TF too).
// RayGroups becomes PerRay where the device's local memory cannot hold the groups' copies of the sums (the returned
// cache's `layout` says which).
std::shared_ptr<const SingleTfCache> compact_run_cache(const DeviceVolume& volume, const RunCache& cache,
                                                       SingleTfLayout layout = SingleTfLayout::RayGroups);

// Sums of one TF over `compact` (lanes = 1): bit for bit the sums run_population gives for that TF.
PopulationSums run_single_tf(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                             const SingleTfCache& compact, const TfTable& tf);

// The build options of single_tf.cl (population.cl's and the ray group size).
std::string single_tf_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);

// The walk kernel of `compact`'s layout alone over the factors of the last TF, launched and waited for (its sums are
// left in compact.sums unzeroed): the milliseconds from enqueue to completion. For bench/bench_single_tf.cpp.
double run_single_tf_walk_only(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                               const SingleTfCache& compact);

}  // namespace vh

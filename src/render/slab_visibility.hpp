// Host side of kernels/slab_visibility.cl: visibility histograms of a volume cut into depth slabs along z, each slab
// uploaded in turn (out of core), so a volume larger than the device runs (docs/scale-out.md).
#pragma once
#include <cstdint>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "core/tf_table.hpp"
#include "core/volume.hpp"

namespace vh {

// The voxel layers [bounds[s], bounds[s+1]) of slab s of `slabs` along z: bounds[s] = floor(s nz / slabs).
// Throws UsageError unless 1 <= slabs <= nz.
std::vector<std::int64_t> slab_bounds(std::int64_t nz, int slabs);

// The voxels of layers [z_begin, z_end) plus one ghost layer each side where the volume has one (trilinear samples
// of the slab's positions read the layer beyond); the first layer of the result is max(0, z_begin - 1).
Volume slab_volume(const Volume& volume, std::int64_t z_begin, std::int64_t z_end);

enum class SlabMode {
    // Each view's slabs in the order its rays cross them, the whole ray state (T, the open run, compensations,
    // flags) carried from slab to slab: the histograms equal the single-volume march bit for bit.
    Carry,
    // Two passes, as ranks holding one slab each do it: every slab's per-ray transmittance from T = 1, their
    // exclusive front-to-back product, then every slab from its incoming T. Counts exact; sums within the bound of
    // docs/scale-out.md (runs end at slab boundaries and T is a product in another order).
    TwoPass
};

struct SlabRun {
    std::vector<ViewHistogram> views;
    std::uint64_t uploads = 0;           // slab uploads
    std::uint64_t largest_slab_bytes = 0;
    std::uint64_t boundary_bytes = 0;    // per view and slab boundary: the incoming-T image (TwoPass)
    double kernel_ms = 0.0;
};

// The histograms of engine.compute(tf, settings, views) on `volume`, computed over `slabs` slabs.
SlabRun compute_in_slabs(ClRuntime& runtime, const Volume& volume, KernelConfig config, const TfTable& tf,
                         const HistogramSettings& settings, const std::vector<View>& views, int slabs,
                         SlabMode mode = SlabMode::Carry);

// The smallest slab count whose slab (and the launch's other buffers, estimated) fits the device's memory limits;
// 1 when the whole volume fits.
int slabs_for_device(const ClRuntime& runtime, const Volume& volume);

}  // namespace vh

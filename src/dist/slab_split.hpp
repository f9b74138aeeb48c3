// Depth slabs split across the ranks of a World: each rank holds a contiguous block of the slabs, the incoming
// transmittance of its slabs comes from an MPI_Exscan of depth images, rank 0 receives the summed histograms.
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "core/tf_table.hpp"
#include "core/volume.hpp"
#include "dist/world.hpp"

namespace vh::dist {

// What one rank did (docs/scale-out.md).
struct SlabSplitStats {
    int first_slab = 0, last_slab = 0;        // this rank's slabs [first, last)
    std::uint64_t slab_bytes = 0;             // its slabs' voxels with ghost layers, each uploaded once
    std::uint64_t boundary_bytes_per_view = 0;  // the depth image of one view: 8 bytes per ray
    std::uint64_t exscan_bytes = 0;           // the images this rank passed to MPI_Exscan (all direction groups)
    double pass1_ms = 0.0, exchange_ms = 0.0, pass2_ms = 0.0, reduce_ms = 0.0, kernel_ms = 0.0;
};

// The histograms of every view over `slabs` depth slabs, the slabs split across the ranks: rank r holds the slabs
// block(slabs, N, r) (none when slabs < N and r has none), cut from `volume` (whose voxels it then drops, keeping the
// header), uploaded once each. Per direction group of the views: pass 1 gives each own slab's depth image; the
// block's depth_sum goes into World::exscan_depths (rank order for views crossing the slabs upward, reverse rank
// order downward), which gives the first own slab (in the order the rays cross them) its incoming image; pass 2
// accumulates every own slab. The integer totals are summed on rank 0, which alone returns the histograms (the
// others return none). The same bytes for every N, and as TwoPass on one device (SlabMode::TwoPass): every value
// passed between slabs and ranks is an integer, every sum exact.
std::vector<ViewHistogram> compute_slabs_across_ranks(const World& world, ClRuntime& runtime, Volume volume,
                                                      KernelConfig config, const TfTable& tf,
                                                      const HistogramSettings& settings,
                                                      std::pair<double, double> range, const std::vector<View>& views,
                                                      int slabs, SlabSplitStats* stats = nullptr);

}  // namespace vh::dist

// Depth slabs across ranks: pass 1 on the own slabs, MPI_Exscan of depth images, pass 2, integer totals to rank 0.
#include "dist/slab_split.hpp"

#include <algorithm>
#include <chrono>
#include <memory>

#include "dist/view_split.hpp"
#include "render/slab_visibility.hpp"

namespace vh::dist {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

std::vector<ViewHistogram> compute_slabs_across_ranks(const World& world, ClRuntime& runtime, Volume volume,
                                                      KernelConfig config, const TfTable& tf,
                                                      const HistogramSettings& settings,
                                                      std::pair<double, double> range, const std::vector<View>& views,
                                                      int slabs, SlabSplitStats* stats) {
    SlabSplitStats s;
    TwoPassSlabs passes(runtime, volume, config, tf, settings, range, views, slabs);
    const auto [first, last] = block(static_cast<std::size_t>(slabs), world.size(), world.rank());
    s.first_slab = static_cast<int>(first);
    s.last_slab = static_cast<int>(last);
    // This rank's slabs on its device, held for both passes of every group; then the whole volume's voxels go.
    std::vector<std::unique_ptr<UploadedSlab>> own;
    for (std::size_t k = first; k < last; ++k) {
        own.push_back(std::make_unique<UploadedSlab>(runtime, volume, passes.bounds(), static_cast<int>(k)));
        s.slab_bytes += own.back()->part().data.size();
    }
    volume.data = VoxelBuffer{};
    s.boundary_bytes_per_view = passes.rays_per_view() * sizeof(std::uint64_t);
    for (int g = 0; g < passes.groups(); ++g) {
        // The own slabs front to back: ascending slab (and rank) order, or descending for views crossing down.
        std::vector<const UploadedSlab*> order;
        for (const auto& slab : own) order.push_back(slab.get());
        if (passes.descends(g)) std::reverse(order.begin(), order.end());
        auto t0 = Clock::now();
        std::vector<DepthImage> depths;
        DepthImage incoming(passes.rays(g), 0);  // first the block's own depth, then what lies in front of it
        for (const UploadedSlab* slab : order) {
            depths.push_back(passes.depth(g, *slab));
            add_depths(incoming, depths.back());
        }
        s.pass1_ms += ms_since(t0);
        t0 = Clock::now();
        world.exscan_depths(incoming, passes.descends(g));
        s.exchange_ms += ms_since(t0);
        s.exscan_bytes += incoming.size() * sizeof(std::uint64_t);
        t0 = Clock::now();
        for (std::size_t k = 0; k < order.size(); ++k) {
            passes.accumulate(g, *order[k], incoming);
            add_depths(incoming, depths[k]);
        }
        s.pass2_ms += ms_since(t0);
    }
    const auto t0 = Clock::now();
    std::vector<std::uint64_t> totals = passes.totals();
    world.sum_to_root(totals);
    s.reduce_ms = ms_since(t0);
    s.kernel_ms = passes.kernel_ms();
    if (stats) *stats = s;
    if (!world.is_root()) return {};
    return passes.histograms(totals);
}

}  // namespace vh::dist

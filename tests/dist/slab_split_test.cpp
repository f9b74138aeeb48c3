// Slabs across ranks in a world of one process (not under mpirun: no MPI call): every slab on this rank, the exscan
// the identity, and the histograms bit for bit the one-device two passes (SlabMode::TwoPass). The runs with several
// ranks are the mpirun runs of mpi_cli_test.cpp.
#include <gtest/gtest.h>

#include "dist/slab_split.hpp"
#include "io/volume_reader.hpp"
#include "render/slab_visibility.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"
#include "tf/transfer_function.hpp"

namespace vh {
namespace {

TEST(SlabSplit, OneProcessEqualsTheOneDeviceTwoPassesAndStatesWhatItHeld) {
    int argc = 1;
    char name[] = "slab_split_test";
    char* args[] = {name, nullptr};
    char** argv = args;
    const dist::World world(argc, argv);
    ASSERT_EQ(world.size(), 1);
    const Volume volume = read_volume((test::project_dir() / "data/headsq_quarter.nhdr").string());
    HistogramSettings settings;
    settings.bins = 24;
    settings.ray_spacing = 2.5;
    const std::pair<double, double> range = volume.min_max();
    const TfTable table = sample_table(ramp_transfer_function(), settings.tf_entries, range.first, range.second);
    const KernelConfig config = default_kernel_config(test::runtime().info().type);
    const std::vector<View> views = {{10.0, 30.0}, {200.0, -45.0}, {0.0, 0.0}};
    for (int k : {1, 3, 4}) {
        const SlabRun one = compute_in_slabs(test::runtime(), volume, config, table, settings, views, k, SlabMode::TwoPass);
        dist::SlabSplitStats stats;
        const std::vector<ViewHistogram> split = dist::compute_slabs_across_ranks(
            world, test::runtime(), volume, config, table, settings, range, views, k, &stats);
        ASSERT_EQ(split.size(), views.size());
        for (std::size_t v = 0; v < views.size(); ++v) {
            EXPECT_EQ(split[v].count, one.views[v].count) << k << ", view " << v;
            EXPECT_EQ(split[v].visibility_sum, one.views[v].visibility_sum) << k << ", view " << v;
            EXPECT_EQ(split[v].ray_opacity_sum, one.views[v].ray_opacity_sum) << k << ", view " << v;
        }
        EXPECT_EQ(stats.first_slab, 0);
        EXPECT_EQ(stats.last_slab, k);
        // every layer once plus two ghost layers per inner boundary
        const std::uint64_t layer = volume.data.size() / static_cast<std::uint64_t>(volume.dims[2]);
        EXPECT_EQ(stats.slab_bytes, volume.data.size() + 2 * static_cast<std::uint64_t>(k - 1) * layer);
        EXPECT_EQ(stats.boundary_bytes_per_view, one.boundary_bytes);
        EXPECT_EQ(stats.boundary_bytes_per_view % 8, 0u);
    }
}

}  // namespace
}  // namespace vh

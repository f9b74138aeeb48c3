// Depth slabs (render/slab_visibility.hpp) against the single-volume histograms: the carried march bit for bit, the
// two-pass restart with counts exact and sums within the bound of docs/scale-out.md, for K = 2, 3, 5 and oblique
// views on every shipped volume (and every shared dataset, Datasets*), and a volume over a forced small device limit.
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "render/kernel_view.hpp"
#include "render/slab_visibility.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

const std::vector<View> kViews = {{0.0, 0.0}, {90.0, 0.0}, {33.0, -61.0}, {217.0, 47.0}, {0.0, 90.0}, {145.0, -90.0}};

struct Case {
    std::string path;
    Interpolation interpolation;
};

void expect_slabs_match(const Volume& volume, Interpolation interpolation, const std::string& what) {
    HistogramSettings settings;
    settings.bins = 48;
    settings.step = 0.9;
    settings.ray_spacing = 2.5;
    settings.interpolation = interpolation;
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    HistogramEngine engine(test::runtime(), volume, config);
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = sample_table(ramp_transfer_function(), settings.tf_entries, lo, hi);
    const std::vector<ViewHistogram> whole = engine.compute(table, settings, kViews);
    const ViewGeometry g = make_view_geometry(volume, kViews[0], settings.step, settings.ray_spacing);
    const double unit = std::ldexp(1.0, -fixed_bits_for(g, config.max_fixed_bits));
    const double rays = static_cast<double>(g.width) * g.height;
    for (int k : {2, 3, 5}) {
        const SlabRun carry = compute_in_slabs(test::runtime(), volume, config, table, settings, kViews, k);
        const SlabRun two = compute_in_slabs(test::runtime(), volume, config, table, settings, kViews, k, SlabMode::TwoPass);
        ASSERT_EQ(carry.views.size(), kViews.size());
        EXPECT_EQ(carry.uploads, static_cast<std::uint64_t>(k) * 2);  // views crossing up and down: K uploads each
        EXPECT_LT(carry.largest_slab_bytes, volume.data.size());
        for (std::size_t v = 0; v < kViews.size(); ++v) {
            const std::string at = what + ", K = " + std::to_string(k) + ", view " + std::to_string(v);
            EXPECT_EQ(carry.views[v].count, whole[v].count) << at;
            EXPECT_EQ(carry.views[v].visibility_sum, whole[v].visibility_sum) << at;
            EXPECT_EQ(carry.views[v].visibility, whole[v].visibility) << at;
            EXPECT_EQ(carry.views[v].ray_opacity_sum, whole[v].ray_opacity_sum) << at;
            EXPECT_EQ(two.views[v].count, whole[v].count) << at;
            // Two passes: a run split at a boundary rounds twice (one unit), T_in a product in another order.
            double total = 0.0;
            for (double s : whole[v].visibility_sum) total += s;
            const double bound = (k - 1) * rays * unit + 1e-12 * total;
            double total_error = 0.0;
            for (std::size_t b = 0; b < whole[v].visibility_sum.size(); ++b) {
                const double error = std::abs(two.views[v].visibility_sum[b] - whole[v].visibility_sum[b]);
                EXPECT_LE(error, bound) << at << ", bin " << b;
                total_error += error;
            }
            EXPECT_LE(total_error, bound) << at;
            EXPECT_NEAR(two.views[v].ray_opacity_sum, whole[v].ray_opacity_sum, bound) << at;
        }
    }
}

TEST(Slabs, EveryShippedVolumeMatchesTheSingleVolumeForThreeSlabCounts) {
    for (const Case& c : {Case{"data/neghip.nhdr", Interpolation::Trilinear}, Case{"data/neghip.nhdr", Interpolation::Nearest},
                          Case{"data/engine_crop.nhdr", Interpolation::Trilinear},
                          Case{"data/headsq_quarter.nhdr", Interpolation::Trilinear},
                          Case{"data/headsq_quarter.nhdr", Interpolation::Nearest}}) {
        const Volume volume = read_volume((test::project_dir() / c.path).string());
        expect_slabs_match(volume, c.interpolation, c.path + " " + to_string(c.interpolation));
    }
}

TEST(DatasetsSlabs, EverySharedDatasetMatchesTheSingleVolume) {
    VISHIST_REQUIRE_DATASETS();
    for (const char* path : {"neghip/neghip.nhdr", "engine/engine.nhdr", "headsq_quarter_mri/headsq_quarter.nhdr",
                             "cthead/CThead.nhdr", "lidc2_chest_ct/LIDC2.nhdr", "mri_colin27/ch2.nhdr"}) {
        const Volume volume = read_volume(test::shared_data(path).string());
        expect_slabs_match(volume, Interpolation::Trilinear, path);
    }
}

TEST(Slabs, BoundsAndGhostLayers) {
    EXPECT_EQ(slab_bounds(10, 3), (std::vector<std::int64_t>{0, 3, 6, 10}));
    EXPECT_THROW(slab_bounds(4, 5), UsageError);
    EXPECT_THROW(slab_bounds(4, 0), UsageError);
    Volume v = test::constant_volume({2, 2, 6}, 0.0);
    for (std::size_t i = 0; i < v.data.size(); ++i) v.data[i] = static_cast<std::byte>(i / 4);  // value = z
    const Volume middle = slab_volume(v, 2, 4);  // layers 1..4: one ghost each side
    EXPECT_EQ(middle.dims[2], 4);
    EXPECT_EQ(middle.value(0, 0, 0), 1.0);
    EXPECT_EQ(middle.value(1, 1, 3), 4.0);
    EXPECT_EQ(slab_volume(v, 0, 2).dims[2], 3);  // no ghost below the volume
    EXPECT_EQ(slab_volume(v, 4, 6).dims[2], 3);
}

// With the device limited below the volume's size the whole-volume engine refuses it, and the slab count chosen
// from the device runs it to the same histograms.
TEST(Slabs, AVolumeOverAForcedSmallDeviceLimitRunsInSlabs) {
    const Volume volume = read_volume((test::project_dir() / "data/headsq_quarter.nhdr").string());
    HistogramSettings settings;
    settings.bins = 32;
    settings.ray_spacing = 2.0;
    HistogramEngine engine(test::runtime(), volume);
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = sample_table(ramp_transfer_function(), settings.tf_entries, lo, hi);
    const std::vector<ViewHistogram> whole = engine.compute(table, settings, kViews);
    const std::string limit = std::to_string(volume.data.size() / 3);
    ::setenv("VISHIST_DEVICE_MEMORY_LIMIT", limit.c_str(), 1);
    ClRuntime small;
    ::unsetenv("VISHIST_DEVICE_MEMORY_LIMIT");
    EXPECT_THROW(HistogramEngine(small, volume), Error);
    const int k = slabs_for_device(small, volume);
    EXPECT_GE(k, 6);  // each slab at most half of a third of the volume, ghosts included
    const SlabRun run = compute_in_slabs(small, volume, default_kernel_config(small.info().type), table, settings, kViews, k);
    EXPECT_LE(run.largest_slab_bytes, volume.data.size() / 6);
    for (std::size_t v = 0; v < kViews.size(); ++v) {
        EXPECT_EQ(run.views[v].count, whole[v].count) << v;
        EXPECT_EQ(run.views[v].visibility_sum, whole[v].visibility_sum) << v;
    }
}

}  // namespace
}  // namespace vh

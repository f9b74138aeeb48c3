// Depth slabs (render/slab_visibility.hpp) against the single-volume histograms: the carried march bit for bit, the
// two-pass restart with counts exact and sums within the bound of docs/scale-out.md, for K = 2, 3, 5 and oblique
// views on every shipped volume (and every shared dataset, Datasets*), and a volume over a forced small device limit.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>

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

// Records every advance(done, total) of a slab run.
struct RecordedProgress : ProgressSink {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> calls;
    void advance(std::uint64_t done, std::uint64_t total) override { calls.emplace_back(done, total); }
};

// The progress of a slab run counts its slab launches, one per upload: 0, 1, ..., total of one fixed total.
void expect_progress_counts_launches(const RecordedProgress& progress, const SlabRun& run, const std::string& what) {
    ASSERT_EQ(progress.calls.size(), run.uploads + 1) << what;
    for (std::size_t i = 0; i < progress.calls.size(); ++i) {
        EXPECT_EQ(progress.calls[i].first, i) << what;
        EXPECT_EQ(progress.calls[i].second, run.uploads) << what;
    }
}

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
        RecordedProgress carry_progress, two_progress;
        const SlabRun carry =
            compute_in_slabs(test::runtime(), volume, config, table, settings, kViews, k, SlabMode::Carry, &carry_progress);
        const SlabRun two =
            compute_in_slabs(test::runtime(), volume, config, table, settings, kViews, k, SlabMode::TwoPass, &two_progress);
        expect_progress_counts_launches(carry_progress, carry, what + ", carry, K = " + std::to_string(k));
        expect_progress_counts_launches(two_progress, two, what + ", two passes, K = " + std::to_string(k));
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

// The depth images a slab boundary carries: integers whose saturating sum is exact and associative, exp(-tau) within a
// few ulps of the transmittance it came from.
TEST(SlabDepths, FixedPointDepthRoundTripsAndSumsAssociatively) {
    EXPECT_EQ(optical_depth(1.0, -1.0), 0u);
    EXPECT_EQ(optical_depth(1.0, 0.0), 0u);
    EXPECT_EQ(optical_depth(0.0, -1.0), kDepthOpaque);
    EXPECT_LT(optical_depth(1e-300, -1.0), kDepthOpaque);  // tau = 690.8: still a transmittance
    EXPECT_EQ(depth_transmittance(0), 1.0);
    EXPECT_EQ(depth_opacity(0), 0.0);
    EXPECT_EQ(depth_transmittance(kDepthOpaque), 0.0);
    EXPECT_EQ(depth_opacity(kDepthOpaque), 1.0);
    // exp(-tau) loses about tau ulps of tau's own rounding (tau < 745 for any T > 0): (4 + 2 tau) ulps allowed
    constexpr double eps = std::numeric_limits<double>::epsilon();
    for (double t : {0.999999999, 0.75, 0.5, 0.125, 1e-3, 1e-9, 1e-100, 1e-300}) {
        const std::uint64_t d = optical_depth(t, -1.0);
        EXPECT_NEAR(depth_transmittance(d), t, (4 - 2 * std::log(t)) * eps * t) << t;
        EXPECT_NEAR(depth_opacity(d), 1.0 - t, 8 * eps) << t;
    }
    // from a small opacity (the float path): tau = -log1p(-o), accurate to the opacity's own ulps
    for (double o : {1e-12, 3e-7, 0.01, 0.49}) {
        const std::uint64_t d = optical_depth(1.0 - o, o);
        EXPECT_NEAR(depth_opacity(d), o, 8 * eps * o + 0x1p-52) << o;
    }
    // the product of transmittances is the sum of depths
    const std::uint64_t a = optical_depth(0.3, -1.0), b = optical_depth(0.6, -1.0);
    EXPECT_NEAR(depth_transmittance(depth_sum(a, b)), 0.18, 1e-15);
    std::uint64_t x = 0x9e3779b97f4a7c15ull;
    auto next = [&] {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        return x % (kDepthOpaque + 1);
    };
    for (int i = 0; i < 10000; ++i) {
        const std::uint64_t p = next(), q = i % 2 ? next() >> 8 : next(), r = i % 3 ? next() >> 20 : next();
        EXPECT_EQ(depth_sum(depth_sum(p, q), r), depth_sum(p, depth_sum(q, r)));
        EXPECT_EQ(depth_sum(p, q), depth_sum(q, p));
        EXPECT_LE(depth_sum(p, q), kDepthOpaque);
    }
    EXPECT_EQ(depth_sum(kDepthOpaque, kDepthOpaque), kDepthOpaque);
}

// Ranks holding blocks of the slabs, simulated in one process: N "ranks", each a TwoPassSlabs over its block only,
// the exscan done by hand in the group's crossing order, the totals summed: bit for bit the one-device two passes
// for every N (also N > K, ranks without a slab), on views crossing up, down and flat.
TEST(Slabs, TwoPassesOverBlocksOfSlabsEqualOneDeviceForEveryBlocking) {
    const Volume volume = read_volume((test::project_dir() / "data/engine_crop.nhdr").string());
    HistogramSettings settings;
    settings.bins = 40;
    settings.step = 0.8;
    settings.ray_spacing = 3.0;
    const std::pair<double, double> range = volume.min_max();
    const TfTable table = sample_table(ramp_transfer_function(), settings.tf_entries, range.first, range.second);
    const KernelConfig config = default_kernel_config(test::runtime().info().type);
    const int k = 5;
    const SlabRun one = compute_in_slabs(test::runtime(), volume, config, table, settings, kViews, k, SlabMode::TwoPass);
    EXPECT_EQ(one.uploads, 2u * 2u * k);  // two passes, two direction groups
    for (int ranks : {1, 2, 3, 7}) {
        std::vector<std::unique_ptr<TwoPassSlabs>> rank;
        std::vector<std::vector<std::unique_ptr<UploadedSlab>>> own(static_cast<std::size_t>(ranks));
        for (int r = 0; r < ranks; ++r) {
            rank.push_back(std::make_unique<TwoPassSlabs>(test::runtime(), volume, config, table, settings, range,
                                                          kViews, k));
            for (int s = k * r / ranks; s < k * (r + 1) / ranks; ++s)
                own[static_cast<std::size_t>(r)].push_back(
                    std::make_unique<UploadedSlab>(test::runtime(), volume, rank[0]->bounds(), s));
        }
        for (int g = 0; g < rank[0]->groups(); ++g) {
            const bool down = rank[0]->descends(g);
            // per rank, its slabs front to back, their depths, and the block's sum
            std::vector<std::vector<DepthImage>> depths(static_cast<std::size_t>(ranks));
            std::vector<DepthImage> block(static_cast<std::size_t>(ranks), DepthImage(rank[0]->rays(g), 0));
            for (int r = 0; r < ranks; ++r) {
                auto& mine = own[static_cast<std::size_t>(r)];
                if (down) std::reverse(mine.begin(), mine.end());
                for (const auto& slab : mine) {
                    depths[static_cast<std::size_t>(r)].push_back(rank[static_cast<std::size_t>(r)]->depth(g, *slab));
                    add_depths(block[static_cast<std::size_t>(r)], depths[static_cast<std::size_t>(r)].back());
                }
            }
            DepthImage before(rank[0]->rays(g), 0);  // the exscan, in rank order up, reverse rank order down
            for (int i = 0; i < ranks; ++i) {
                const std::size_t r = static_cast<std::size_t>(down ? ranks - 1 - i : i);
                DepthImage incoming = before;
                add_depths(before, block[r]);
                for (std::size_t j = 0; j < own[r].size(); ++j) {
                    rank[r]->accumulate(g, *own[r][j], incoming);
                    add_depths(incoming, depths[r][j]);
                }
            }
        }
        std::vector<std::uint64_t> totals = rank[0]->totals();
        for (int r = 1; r < ranks; ++r) {
            const std::vector<std::uint64_t> t = rank[static_cast<std::size_t>(r)]->totals();
            for (std::size_t i = 0; i < t.size(); ++i) totals[i] += t[i];
        }
        const std::vector<ViewHistogram> split = rank[0]->histograms(totals);
        ASSERT_EQ(split.size(), kViews.size());
        for (std::size_t v = 0; v < kViews.size(); ++v) {
            const std::string at = std::to_string(ranks) + " ranks, view " + std::to_string(v);
            EXPECT_EQ(split[v].count, one.views[v].count) << at;
            EXPECT_EQ(split[v].visibility_sum, one.views[v].visibility_sum) << at;
            EXPECT_EQ(split[v].ray_opacity_sum, one.views[v].ray_opacity_sum) << at;
            EXPECT_EQ(split[v].terminated_rays, one.views[v].terminated_rays) << at;
        }
    }
}

}  // namespace
}  // namespace vh

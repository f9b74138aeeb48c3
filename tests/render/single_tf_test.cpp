// The one-TF path over the compacted run cache (kernels/single_tf.cl) against the population launch it replaces.
#include <random>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "render/single_tf.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

// TFs of every kind the arithmetic treats apart: smooth, mostly clear, hard 0/1, tiny, zero, opaque.
std::vector<TfTable> single_tfs(int entries, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::vector<TfTable> tfs(14);
    for (std::size_t p = 0; p < tfs.size(); ++p) {
        tfs[p].entries = entries;
        for (int i = 0; i < entries; ++i) {
            double a = (rng() >> 11) * 0x1.0p-53;
            if (p % 7 == 1) a = a * a * a;
            if (p % 7 == 2) a = i % 3 ? 0.0 : 1.0;
            if (p % 7 == 3) a = 1e-7;
            if (p % 7 == 4) a = i < entries / 3 ? 0.0 : a;  // transparent low values (air)
            if (p % 7 == 5) a = 1.0 - 1e-9 * a;             // nearly opaque: rays stop early
            if (p == 13) a = 0.0;
            tfs[p].alpha.push_back(a);
        }
    }
    return tfs;
}

// The single path (one TF per call) equals the population launch (single_tf_path off) bit for bit.
void expect_single_equals_population(const Volume& volume, HistogramSettings settings, const View& view) {
    KernelConfig single = default_kernel_config(test::runtime().info().type), population = single;
    single.single_tf_path = true;
    population.single_tf_path = false;
    HistogramEngine fast(test::runtime(), volume, single), slow(test::runtime(), volume, population);
    const auto tfs = single_tfs(settings.tf_entries, 5);
    ASSERT_TRUE(fast.run_cache_applies(tfs, settings));
    for (std::size_t p = 0; p < tfs.size(); ++p) {
        const ViewHistogram a = fast.compute_many({tfs[p]}, settings, view).front();
        const ViewHistogram b = slow.compute_many({tfs[p]}, settings, view).front();
        EXPECT_EQ(a.count, b.count) << "tf " << p;
        EXPECT_EQ(a.visibility_sum, b.visibility_sum) << "tf " << p;
        EXPECT_EQ(a.ray_opacity_sum, b.ray_opacity_sum) << "tf " << p;
        EXPECT_EQ(a.visibility, b.visibility) << "tf " << p;
    }
    // A batch still goes through the population launch and agrees with the single calls.
    const auto batch = fast.compute_many(tfs, settings, view);
    for (std::size_t p = 0; p < tfs.size(); ++p)
        EXPECT_EQ(batch[p].visibility_sum, fast.compute_many({tfs[p]}, settings, view).front().visibility_sum);
}

TEST(SingleTf, EqualsThePopulationLaunchBitForBit) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        HistogramSettings settings;
        settings.interpolation = interpolation;
        settings.bins = 48;
        settings.step = 0.7;
        expect_single_equals_population(volume, settings, {25, 10});
        settings.bins = 32;
        settings.step = 2.0;
        settings.ray_spacing = 0.75;
        expect_single_equals_population(volume, settings, {0, 0});
    }
}

TEST(DatasetsSingleTf, EqualsThePopulationLaunchBitForBit) {
    VISHIST_REQUIRE_DATASETS();
    for (const char* name : {"engine/engine.nhdr", "cthead/CThead.nhdr"}) {
        const Volume volume = read_volume(test::shared_data(name).string());
        HistogramSettings settings;
        settings.ray_spacing = 2.0;
        expect_single_equals_population(volume, settings, {0, 0});
        settings.interpolation = Interpolation::Nearest;
        expect_single_equals_population(volume, settings, {40, -20});
    }
}

// The walk over ray groups (single_tf_groups, the default layout) equals the walk one ray after the other
// (single_tf_walk) bit for bit, sums and opacity, TF after TF on one compacted cache of each layout.
void expect_groups_equal_per_ray(const Volume& volume, const HistogramSettings& settings, const View& view) {
    HistogramEngine engine(test::runtime(), volume, default_kernel_config(test::runtime().info().type));
    const auto tfs = single_tfs(settings.tf_entries, 11);
    engine.compute_many({tfs[0]}, settings, view);
    const RunCache& cache = engine.run_cache(settings, view);
    const auto groups = compact_run_cache(*engine.device_volume(), cache);
    const auto per_ray = compact_run_cache(*engine.device_volume(), cache, SingleTfLayout::PerRay);
    ASSERT_TRUE(groups && per_ray);
    ASSERT_EQ(groups->layout, SingleTfLayout::RayGroups);
    EXPECT_GE(groups->walked_runs, cache.info.runs);
    std::uint64_t total = 0;
    for (std::size_t p = 0; p < tfs.size(); ++p) {
        const PopulationSums a = run_single_tf(*engine.device_volume(), engine.config(), cache, *groups, tfs[p]);
        const PopulationSums b = run_single_tf(*engine.device_volume(), engine.config(), cache, *per_ray, tfs[p]);
        EXPECT_EQ(a.sums, b.sums) << "tf " << p << " view " << view.yaw << "," << view.pitch;
        EXPECT_EQ(a.opacity, b.opacity) << "tf " << p;
        for (std::uint64_t v : a.sums) total += v;
    }
    EXPECT_GT(total, 0u);  // not a comparison of zeros
}

TEST(SingleTf, RayGroupsEqualOneRayAfterTheOtherBitForBit) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        HistogramSettings settings;
        settings.interpolation = interpolation;
        settings.bins = 48;
        settings.step = 0.7;
        expect_groups_equal_per_ray(volume, settings, {25, 10});
        expect_groups_equal_per_ray(volume, settings, {90, 45});
        settings.bins = 32;
        settings.step = 2.0;
        settings.ray_spacing = 0.75;
        expect_groups_equal_per_ray(volume, settings, {0, 0});
    }
}

TEST(DatasetsSingleTf, RayGroupsEqualOneRayAfterTheOtherBitForBit) {
    VISHIST_REQUIRE_DATASETS();
    for (const char* name : {"engine/engine.nhdr", "cthead/CThead.nhdr"}) {
        const Volume volume = read_volume(test::shared_data(name).string());
        HistogramSettings settings;
        expect_groups_equal_per_ray(volume, settings, {0, 0});
        settings.ray_spacing = 2.0;
        settings.interpolation = Interpolation::Nearest;
        expect_groups_equal_per_ray(volume, settings, {40, -20});
    }
}

// The queued sequence over buffers kept with the compacted cache equals the previous one (buffers made per call, a
// wait per kernel) bit for bit, call after call: the kept sums are zeroed and the kept tables rewritten each time,
// so a TF's result does not depend on the TF before it (the same TF again gives the same sums).
TEST(SingleTf, KeptBuffersEqualPerCallBuffersCallAfterCall) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    HistogramSettings settings;
    settings.bins = 48;
    KernelConfig kept = default_kernel_config(test::runtime().info().type), per_call = kept;
    kept.single_tf_per_call_buffers = false;
    per_call.single_tf_per_call_buffers = true;
    HistogramEngine fast(test::runtime(), volume, kept), slow(test::runtime(), volume, per_call);
    const auto tfs = single_tfs(settings.tf_entries, 9);
    const ViewHistogram first = fast.compute_many({tfs[0]}, settings, {30, 15}).front();
    for (std::size_t p = 0; p < tfs.size(); ++p) {
        const ViewHistogram a = fast.compute_many({tfs[p]}, settings, {30, 15}).front();
        const ViewHistogram b = slow.compute_many({tfs[p]}, settings, {30, 15}).front();
        EXPECT_EQ(a.visibility_sum, b.visibility_sum) << "tf " << p;
        EXPECT_EQ(a.ray_opacity_sum, b.ray_opacity_sum) << "tf " << p;
    }
    const ViewHistogram again = fast.compute_many({tfs[0]}, settings, {30, 15}).front();
    EXPECT_EQ(again.visibility_sum, first.visibility_sum);
    EXPECT_EQ(again.ray_opacity_sum, first.ray_opacity_sum);
    double total = 0;
    for (double v : first.visibility_sum) total += v;
    EXPECT_GT(total, 0.0);  // the TF is visible at all: the comparison is not of zeros
}

}  // namespace
}  // namespace vh

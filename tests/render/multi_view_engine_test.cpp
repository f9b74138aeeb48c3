// compute_many_views: all views' run caches in one launch, bit for bit the per-view compute_many results.
#include <random>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

std::vector<TfTable> random_tables(int count, int entries, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::vector<TfTable> tfs(count);
    for (int p = 0; p < count; ++p) {
        tfs[p].entries = entries;
        for (int i = 0; i < entries; ++i) {
            double a = (rng() >> 11) * 0x1.0p-53;
            if (p % 4 == 1) a = i % 3 ? 0.0 : 1.0;  // hard 0/1 extremes
            tfs[p].alpha.push_back(a * a);
        }
    }
    return tfs;
}

void expect_identical(const ViewHistogram& a, const ViewHistogram& b, const std::string& what) {
    EXPECT_EQ(a.view.yaw, b.view.yaw) << what;
    EXPECT_EQ(a.view.pitch, b.view.pitch) << what;
    EXPECT_EQ(a.count, b.count) << what;
    EXPECT_EQ(a.visibility_sum, b.visibility_sum) << what;
    EXPECT_EQ(a.visibility, b.visibility) << what;
    EXPECT_EQ(a.ray_opacity_sum, b.ray_opacity_sum) << what;
}

TEST(MultiViewEngine, EqualsComputeManyPerViewBitForBit) {
    const Volume volume = read_volume((test::project_dir() / "data/engine_crop.nhdr").string());
    HistogramEngine engine(test::runtime(), volume);
    HistogramSettings settings;
    settings.ray_spacing = 3.0;
    settings.bins = 48;
    const std::vector<View> views{{0, 0}, {45, 10}, {90, -30}, {200, 60}, {33, -17}};
    const auto tfs = random_tables(13, settings.tf_entries, 5);  // 13: two SIMD chunks, one padded
    ASSERT_TRUE(engine.run_cache_applies(tfs, settings));
    const std::uint64_t before = engine.evaluations();
    const auto all = engine.compute_many_views(tfs, settings, views);
    EXPECT_EQ(engine.evaluations() - before, tfs.size() * views.size());
    ASSERT_EQ(all.size(), tfs.size());
    for (std::size_t v = 0; v < views.size(); ++v) {
        const auto one = engine.compute_many(tfs, settings, views[v]);
        for (std::size_t t = 0; t < tfs.size(); ++t) {
            ASSERT_EQ(all[t].size(), views.size());
            expect_identical(all[t][v], one[t], "view " + std::to_string(v) + " tf " + std::to_string(t));
        }
    }
    // The cache is kept: a second call gives the same bytes; a call with other views rebuilds it.
    const auto again = engine.compute_many_views(tfs, settings, views);
    for (std::size_t t = 0; t < tfs.size(); ++t)
        for (std::size_t v = 0; v < views.size(); ++v) expect_identical(again[t][v], all[t][v], "again");
    const std::vector<View> two{views[3], views[0]};
    const auto swapped = engine.compute_many_views(tfs, settings, two);
    for (std::size_t t = 0; t < tfs.size(); ++t) {
        expect_identical(swapped[t][0], all[t][3], "swapped 0");
        expect_identical(swapped[t][1], all[t][0], "swapped 1");
    }
}

TEST(MultiViewEngine, FallsBackToOneLaunchPerTfWithoutTheRunCache) {
    const Volume volume = read_volume((test::project_dir() / "data/engine_crop.nhdr").string());
    HistogramEngine engine(test::runtime(), volume);
    HistogramSettings settings;
    settings.ray_spacing = 4.0;
    settings.bins = 16;
    settings.ert = 0.05;  // early termination: runs cannot be cached
    const std::vector<View> views{{0, 0}, {120, 20}};
    const auto tfs = random_tables(3, settings.tf_entries, 9);
    ASSERT_FALSE(engine.run_cache_applies(tfs, settings));
    const auto all = engine.compute_many_views(tfs, settings, views);
    for (std::size_t t = 0; t < tfs.size(); ++t) {
        const auto direct = engine.compute(tfs[t], settings, views);
        for (std::size_t v = 0; v < views.size(); ++v) expect_identical(all[t][v], direct[v], "fallback");
    }
    EXPECT_THROW(engine.compute_many_views(tfs, settings, {}), UsageError);
}

}  // namespace
}  // namespace vh

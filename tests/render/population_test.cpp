// The run-cache path of compute_many (TF-only re-evaluation) against the full kernel and the CPU reference.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/cpu_reference.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

std::vector<TfTable> random_population(int count, int entries, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::vector<TfTable> tfs(count);
    for (int p = 0; p < count; ++p) {
        tfs[p].entries = entries;
        for (int i = 0; i < entries; ++i) {
            double a = (rng() >> 11) * 0x1.0p-53;
            if (p % 5 == 0) a = a * a * a;              // mostly clear
            if (p % 7 == 1) a = i % 3 ? 0.0 : 1.0;      // hard 0/1 extremes
            if (p % 11 == 2) a = 1e-7;                   // tiny everywhere
            tfs[p].alpha.push_back(a);
        }
    }
    return tfs;
}

// Stated bound: per run the fixed point rounds by 2^-(s+1) in each path, and a run of n samples is one exp() instead
// of n products (relative 1e-12 in double).
void expect_close(const ViewHistogram& cached, const ViewHistogram& full, const std::string& what) {
    ASSERT_EQ(cached.count, full.count) << what;
    for (std::size_t b = 0; b < full.visibility_sum.size(); ++b) {
        const double tolerance = 1e-12 * full.visibility_sum[b] + 2.0 * static_cast<double>(full.count[b]) * 0x1.0p-43;
        EXPECT_NEAR(cached.visibility_sum[b], full.visibility_sum[b], tolerance) << what << " bin " << b;
    }
    EXPECT_NEAR(cached.ray_opacity_sum, full.ray_opacity_sum, 1e-10 * full.ray_opacity_sum + 1e-9) << what;
}

TEST(DatasetsRunCache, PopulationMatchesTheFullKernel) {
    VISHIST_REQUIRE_DATASETS();
    const Volume volume = read_volume(test::shared_data("engine/engine.nhdr").string());
    HistogramEngine engine(test::runtime(), volume);
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        HistogramSettings settings;
        settings.ray_spacing = 3.0;
        settings.bins = 48;          // N = 256 is not a multiple of B: entries straddle bins
        settings.interpolation = interpolation;
        const auto tfs = random_population(20, settings.tf_entries, 7);
        ASSERT_TRUE(engine.run_cache_applies(tfs, settings));
        const View view{33, -17};
        const auto cached = engine.compute_many(tfs, settings, view);
        ASSERT_EQ(cached.size(), tfs.size());
        for (std::size_t p = 0; p < tfs.size(); ++p)
            expect_close(cached[p], engine.compute(tfs[p], settings, {view}).front(), "tf " + std::to_string(p));
        const auto info = engine.run_cache_info();
        ASSERT_TRUE(info.has_value());
        EXPECT_LT(info->runs, info->samples);  // the cache compresses
    }
}

TEST(RunCache, MatchesTheReferenceAndIsDeterministic) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    HistogramSettings settings;
    settings.ray_spacing = 1.5;
    const auto tfs = random_population(9, settings.tf_entries, 11);  // 9: padding to two SIMD chunks
    HistogramEngine engine(test::runtime(), volume);
    const auto first = engine.compute_many(tfs, settings, {0, 0});
    const auto again = engine.compute_many(tfs, settings, {0, 0});
    for (std::size_t p = 0; p < tfs.size(); ++p) {
        EXPECT_EQ(first[p].visibility_sum, again[p].visibility_sum);
        const ViewHistogram ref = reference_histogram(volume, tfs[p], settings, {0, 0});
        EXPECT_EQ(first[p].count, ref.count);
        for (std::size_t b = 0; b < ref.visibility_sum.size(); ++b)
            EXPECT_NEAR(first[p].visibility_sum[b], ref.visibility_sum[b], 1e-9 * ref.visibility_sum[b] + 1e-9);
    }
}

TEST(RunCache, FallsBackWhereRunsCannotApply) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    settings.ert = 0.05;
    const auto tfs = random_population(3, settings.tf_entries, 3);
    HistogramEngine engine(test::runtime(), volume);
    EXPECT_FALSE(engine.run_cache_applies(tfs, settings));
    const auto many = engine.compute_many(tfs, settings, {10, 0});
    for (std::size_t p = 0; p < tfs.size(); ++p)
        EXPECT_EQ(many[p].visibility_sum, engine.compute(tfs[p], settings, {{10, 0}}).front().visibility_sum);
}

}  // namespace
}  // namespace vh

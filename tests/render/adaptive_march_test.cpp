// The adaptive march (brick grid: counting without sampling, skipped compositing, opaque rays) against the full
// march, bit for bit, on the shipped volumes and, where present, every larger dataset (suite Datasets*); with early
// termination within the reported bound; and the work it skips.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "render/visibility_packet_sums.hpp"
#include "render/view_geometry.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"
#include "support/tf_cases.hpp"

namespace vh {
namespace {

const Volume& dataset(const std::string& relative) { return test::cached_volume(relative); }

using test::air_clear_tf;
using test::per_slice_tf;
using test::per_view_tf;

struct Case {
    Interpolation interpolation = Interpolation::Trilinear;
    bool double_accumulation = true;
    bool class_table = true;
    int bins = 32;
};

std::string describe(const Case& c, const std::string& tf) {
    return to_string(c.interpolation) + (c.double_accumulation ? " double" : " float") +
           (c.class_table ? "" : " no-table") + " bins " + std::to_string(c.bins) + " tf " + tf;
}

void expect_equal(const std::vector<ViewHistogram>& adaptive, const std::vector<ViewHistogram>& full,
                  const std::string& what) {
    ASSERT_EQ(adaptive.size(), full.size());
    for (std::size_t v = 0; v < full.size(); ++v) {
        EXPECT_EQ(adaptive[v].count, full[v].count) << what << " view " << v;
        EXPECT_EQ(adaptive[v].visibility_sum, full[v].visibility_sum) << what << " view " << v;
        EXPECT_EQ(adaptive[v].ray_opacity_sum, full[v].ray_opacity_sum) << what << " view " << v;
        EXPECT_EQ(adaptive[v].terminated_rays, full[v].terminated_rays) << what << " view " << v;
    }
}

// Adaptive and full march over the same cases, TFs and views: bitwise equal. Returns the samples the adaptive
// march read from the volume over those it counted.
double expect_adaptive_equals_full(const Volume& volume, double ray_spacing, const std::vector<View>& views,
                                   double ert = 0.0) {
    std::uint64_t sampled = 0, total = 0;
    const ViewGeometry g = make_view_geometry(volume, views.front(), 1.0, ray_spacing);
    const TfTable single = air_clear_tf(256, 0.25), opaque = air_clear_tf(256, 0.3, 40.0);
    std::vector<std::pair<std::string, TfTable>> tfs = {{"air-clear", single}, {"opaque", opaque},
                                                         {"per-slice", per_slice_tf(single, g.samples_per_ray / 2)},
                                                         {"per-view", per_view_tf(single, 2)}};
    TfTable clear = single;
    std::fill(clear.alpha.begin(), clear.alpha.end(), 0.0);
    tfs.push_back({"clear", clear});
    std::vector<Case> cases = {{Interpolation::Trilinear, true, true, 32}, {Interpolation::Nearest, true, true, 32},
                               {Interpolation::Nearest, true, false, 48}, {Interpolation::Trilinear, false, true, 48},
                               {Interpolation::Nearest, false, true, 32}};
    for (const Case& c : cases) {
        KernelConfig config = default_kernel_config(test::runtime().info().type);
        config.adaptive_march = true;
        config.sums_only_min_clear = 0.0;  // the sums-only march for every TF after the first
        config.double_accumulation = c.double_accumulation;
        config.class_table = c.class_table;
        KernelConfig full_config = config, uncached_config = config;
        full_config.adaptive_march = false;
        full_config.count_cache = false;  // the full march on every TF
        full_config.packet_gate_min_clear = 2.0;  // every sample read (the gate counts some without sampling)
        uncached_config.count_cache = false;  // the adaptive march counting on every TF
        // `adaptive` keeps the counts of its first TF: the later TFs (same views and settings) run the sums-only march.
        HistogramEngine adaptive(test::runtime(), volume, config), full(test::runtime(), volume, full_config);
        HistogramEngine uncached(adaptive.device_volume(), uncached_config);
        // `packet`: the CPU default (full march, packet kernel) with the count cache: its later TFs run
        // visibility_packet_sums.cl where the accumulation is double (visibility.cl's sums-only march otherwise).
        KernelConfig packet_config = full_config;
        packet_config.count_cache = true;
        packet_config.packet_gate_min_clear = config.packet_gate_min_clear;  // the CPU default's first TF
        HistogramEngine packet(adaptive.device_volume(), packet_config);
        EXPECT_EQ(uses_packet_sums_kernel(volume, packet.config()),
                  c.double_accumulation && default_kernel_config(test::runtime().info().type).packet_kernel);
        bool first_tf = true;
        HistogramSettings settings;
        settings.ray_spacing = ray_spacing;
        settings.bins = c.bins;
        settings.interpolation = c.interpolation;
        settings.ert = ert;
        for (const auto& [name, tf] : tfs) {
            const auto a = adaptive.compute(tf, settings, views);
            EXPECT_EQ(adaptive.last_timing().counts_cached, !first_tf) << describe(c, name);
            const auto p = packet.compute(tf, settings, views);
            EXPECT_EQ(packet.last_timing().counts_cached, !first_tf) << describe(c, name);
            first_tf = false;
            const auto f = full.compute(tf, settings, views);
            expect_equal(p, f, volume.path + " " + describe(c, name) + " (packet, counts cached after the first TF)");
            expect_equal(a, f, volume.path + " " + describe(c, name) + " (counts cached after the first TF)");
            EXPECT_EQ(full.last_timing().samples_sampled, full.last_timing().samples);
            expect_equal(uncached.compute(tf, settings, views), f, volume.path + " " + describe(c, name) + " counting");
            EXPECT_FALSE(uncached.last_timing().counts_cached);
            sampled += adaptive.last_timing().samples_sampled;
            total += adaptive.last_timing().samples;
        }
    }
    const double share = static_cast<double>(sampled) / static_cast<double>(total);
    std::printf("[ stats    ] %s: adaptive march sampled %.1f%% of %llu samples\n", volume.path.c_str(), 100 * share,
                static_cast<unsigned long long>(total));
    return share;
}

const std::vector<View> kViews = {{0, 0}, {90, 0}, {37, 23}, {200, -40}, {0, 90}};

class AdaptiveMarch : public ::testing::TestWithParam<std::string> {};

TEST_P(AdaptiveMarch, EqualsTheFullMarchBitForBit) {
    if (GetParam().rfind("data/", 0) != 0) VISHIST_REQUIRE_DATASETS();
    const double share = expect_adaptive_equals_full(dataset(GetParam()), 2.5, kViews);
    EXPECT_LT(share, 0.95);  // the brick grid saved sampling: clear TFs and opaque rays are counted by brick
}

TEST_P(AdaptiveMarch, WithEarlyTerminationEqualsTheFullMarchAndStaysWithinTheBound) {
    if (GetParam().rfind("data/", 0) != 0) VISHIST_REQUIRE_DATASETS();
    const Volume& volume = dataset(GetParam());
    expect_adaptive_equals_full(volume, 4.0, {{20, 15}, {110, -30}}, 0.02);
    HistogramSettings settings;
    settings.ray_spacing = 4.0;
    const TfTable tf = air_clear_tf(256, 0.25, 6.0);
    for (bool adaptive : {true, false}) {  // visibility.cl's sums-only march, then visibility_packet_sums.cl's
        KernelConfig config = default_kernel_config(test::runtime().info().type);
        config.adaptive_march = adaptive;
        config.sums_only_min_clear = 0.0;
        HistogramEngine engine(test::runtime(), volume, config);
        settings.ert = 0.0;
        const auto exact = engine.compute(tf, settings, kViews);
        for (double ert : {1e-3, 0.05, 0.3}) {
            settings.ert = ert;
            const auto cut = engine.compute(tf, settings, kViews);
            for (std::size_t v = 0; v < kViews.size(); ++v) {
                EXPECT_EQ(cut[v].count, exact[v].count);
                double dropped = 0.0;
                for (std::size_t b = 0; b < exact[v].visibility_sum.size(); ++b) {
                    EXPECT_LE(cut[v].visibility_sum[b], exact[v].visibility_sum[b] + 1e-9);
                    dropped += exact[v].visibility_sum[b] - cut[v].visibility_sum[b];
                }
                EXPECT_GE(dropped, -1e-9);
                EXPECT_LE(dropped, cut[v].ert_bound + 1e-9) << "ert " << ert << " view " << v;
            }
            EXPECT_TRUE(engine.last_timing().counts_cached);
        }
    }
}

std::string volume_name(const ::testing::TestParamInfo<std::string>& info) {
    const bool shipped = info.param.rfind("data/", 0) == 0;
    std::string name = shipped ? info.param.substr(5, info.param.find('.') - 5) : info.param.substr(0, info.param.find('/'));
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
}

INSTANTIATE_TEST_SUITE_P(Shipped, AdaptiveMarch,
                         ::testing::Values("data/neghip.nhdr", "data/headsq_quarter.nhdr", "data/engine_crop.nhdr"),
                         volume_name);
INSTANTIATE_TEST_SUITE_P(Datasets, AdaptiveMarch,
                         ::testing::Values("engine/engine.nhdr", "cthead/CThead.nhdr", "mri_colin27/ch2.nhdr",
                                           "lidc2_chest_ct/LIDC2.nhdr", "neghip/neghip.nhdr",
                                           "headsq_quarter_mri/headsq_quarter.nhdr"),
                         volume_name);

TEST(AdaptiveMarchWork, ClearTfSamplesOnlyBricksThatStraddleABin) {
    // A clear TF composites nothing, and every single-bin brick is counted without sampling.
    const Volume& volume = dataset("data/engine_crop.nhdr");
    TfTable clear = air_clear_tf(256, 0.0);
    std::fill(clear.alpha.begin(), clear.alpha.end(), 0.0);
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    settings.bins = 4;
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.adaptive_march = true;
    HistogramEngine engine(test::runtime(), volume, config);
    engine.compute(clear, settings, {{30, 20}});
    const EngineTiming& t = engine.last_timing();
    EXPECT_EQ(t.samples_composited, 0u);
    EXPECT_LT(t.samples_sampled, t.samples * 17 / 20);  // measured 78%: engine_crop is cropped to the object
    EXPECT_GT(t.samples, 0u);
}

}  // namespace
}  // namespace vh

// The OpenCL kernel against the double-precision CPU reference on the shipped volumes (data/) and, where the datasets
// folder is present, on every larger dataset (suites named Datasets*, CTest label `datasets`), plus invariants.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/cpu_reference.hpp"
#include "render/histogram_engine.hpp"
#include "render/view_geometry.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

const Volume& dataset(const std::string& relative) { return test::cached_volume(relative); }

bool is_shipped(const std::string& relative) { return relative.rfind("data/", 0) == 0; }

// A TF with structure: a ramp with a bump, so visibility is spread over many bins and occlusion matters.
TfTable structured_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = std::clamp(0.02 * x + 0.25 * std::exp(-std::pow((x - 0.6) / 0.08, 2)), 0.0, 1.0);
    }
    return tf;
}

struct Comparison {
    double max_relative_mean = 0.0;  // over bins holding at least 0.1% of the samples
    double max_relative_count = 0.0;  // over the same bins
    double max_count_difference = 0.0;  // samples, over all bins
};

Comparison compare(const ViewHistogram& kernel, const ViewHistogram& ref) {
    Comparison c;
    std::uint64_t total = 0;
    for (auto n : ref.count) total += n;
    for (std::size_t b = 0; b < ref.count.size(); ++b) {
        const double cr = static_cast<double>(ref.count[b]), ck = static_cast<double>(kernel.count[b]);
        c.max_count_difference = std::max(c.max_count_difference, std::abs(ck - cr));
        if (cr >= 1e-3 * total) c.max_relative_count = std::max(c.max_relative_count, std::abs(ck - cr) / cr);
        if (cr >= 1e-3 * total && ref.visibility[b] > 1e-12)
            c.max_relative_mean =
                std::max(c.max_relative_mean, std::abs(kernel.visibility[b] - ref.visibility[b]) / ref.visibility[b]);
    }
    return c;
}

class DatasetTest : public ::testing::TestWithParam<std::string> {};

TEST_P(DatasetTest, KernelMatchesCpuReference) {
    if (!is_shipped(GetParam())) VISHIST_REQUIRE_DATASETS();
    const Volume& volume = dataset(GetParam());
    HistogramSettings settings;
    settings.ray_spacing = 4.0;  // reduced ray density keeps the double-precision reference fast
    const TfTable tf = structured_tf(settings.tf_entries);
    const std::vector<View> views = {{0.0, 0.0}, {90.0, 0.0}, {37.0, 23.0}};
    HistogramEngine engine(test::runtime(), volume);
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        settings.interpolation = interpolation;
        const auto kernel = engine.compute(tf, settings, views);
        for (std::size_t v = 0; v < views.size(); ++v) {
            const ViewHistogram ref = reference_histogram(volume, tf, settings, views[v]);
            const Comparison c = compare(kernel[v], ref);
            std::printf("[ stats    ] %s %s view (%g, %g): max relative error per bin: mean %.3g, count %.3g; "
                        "max count difference %g samples\n",
                        GetParam().c_str(), to_string(interpolation).c_str(), views[v].yaw, views[v].pitch,
                        c.max_relative_mean, c.max_relative_count, c.max_count_difference);
            // Float sampling positions and values versus double: a few samples land in a neighbouring bin.
            EXPECT_LT(c.max_relative_mean, 1e-3) << "view " << v;
            EXPECT_LT(c.max_relative_count, 1e-3) << "view " << v;
            EXPECT_LE(c.max_count_difference, 4.0) << "view " << v;  // samples that land on the other side of a tie
            EXPECT_NEAR(kernel[v].ray_opacity_sum, ref.ray_opacity_sum, 1e-4 * ref.ray_opacity_sum);
        }
    }
}

TEST_P(DatasetTest, VisibilitySumEqualsRayOpacity) {
    if (!is_shipped(GetParam())) VISHIST_REQUIRE_DATASETS();
    const Volume& volume = dataset(GetParam());
    HistogramSettings settings;
    settings.ray_spacing = 3.0;
    HistogramEngine engine(test::runtime(), volume);
    for (const ViewHistogram& h : engine.compute(structured_tf(256), settings, {{0, 0}, {200, -40}})) {
        double total = 0.0;
        for (double s : h.visibility_sum) total += s;
        ASSERT_GT(total, 0.0);
        EXPECT_NEAR(total, h.ray_opacity_sum, 1e-9 * h.ray_opacity_sum);
    }
}

std::string volume_name(const ::testing::TestParamInfo<std::string>& info) {
    std::string name = is_shipped(info.param) ? info.param.substr(5, info.param.find('.') - 5)
                                              : info.param.substr(0, info.param.find('/'));
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
}

// Shipped in the repository (data/README.md): always run.
INSTANTIATE_TEST_SUITE_P(Shipped, DatasetTest,
                         ::testing::Values("data/neghip.nhdr", "data/headsq_quarter.nhdr", "data/engine_crop.nhdr"),
                         volume_name);
// The datasets folder: run where it is present, reported as skipped where it is not.
INSTANTIATE_TEST_SUITE_P(Datasets, DatasetTest,
                         ::testing::Values("engine/engine.nhdr", "cthead/CThead.nhdr", "mri_colin27/ch2.nhdr",
                                           "lidc2_chest_ct/LIDC2.nhdr"),
                         volume_name);

TEST(KernelInvariants, CountsDoNotDependOnTheTransferFunction) {
    const Volume& volume = dataset("data/neghip.nhdr");
    HistogramSettings settings;
    settings.bins = 64;
    HistogramEngine engine(test::runtime(), volume);
    TfTable opaque;
    opaque.entries = settings.tf_entries;
    opaque.alpha.assign(opaque.entries, 1.0);
    TfTable clear = opaque;
    std::fill(clear.alpha.begin(), clear.alpha.end(), 0.0);
    const std::vector<View> views = {{10, 5}, {123, -60}};
    const auto a = engine.compute(structured_tf(256), settings, views);
    const auto b = engine.compute(opaque, settings, views);
    const auto c = engine.compute(clear, settings, views);
    for (std::size_t v = 0; v < views.size(); ++v) {
        EXPECT_EQ(a[v].count, b[v].count);
        EXPECT_EQ(a[v].count, c[v].count);
        std::uint64_t total = 0;
        for (auto n : a[v].count) total += n;
        EXPECT_GT(total, 0u);
        for (double s : c[v].visibility_sum) EXPECT_EQ(s, 0.0);
    }
}

void expect_bitwise_deterministic(const Volume& volume) {
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    settings.bins = 256;
    const TfTable tf = structured_tf(256);
    const std::vector<View> views = {{30, 10}, {95, 0}};
    std::vector<std::vector<ViewHistogram>> results;
    struct Shape {
        int group_w, group_h, tile_w, tile_h;
    };
    for (Shape shape : {Shape{8, 8, 1, 1}, Shape{16, 4, 1, 1}, Shape{32, 1, 1, 1}, Shape{1, 1, 8, 8}, Shape{2, 2, 4, 2}}) {
        KernelConfig config;
        config.group_width = shape.group_w;
        config.group_height = shape.group_h;
        config.tile_width = shape.tile_w;
        config.tile_height = shape.tile_h;
        HistogramEngine engine(test::runtime(), volume, config);
        results.push_back(engine.compute(tf, settings, views));
        results.push_back(engine.compute(tf, settings, views));  // and across runs
    }
    for (std::size_t r = 1; r < results.size(); ++r)
        for (std::size_t v = 0; v < views.size(); ++v) {
            EXPECT_EQ(results[r][v].visibility_sum, results[0][v].visibility_sum) << "config " << r;
            EXPECT_EQ(results[r][v].count, results[0][v].count) << "config " << r;
            EXPECT_EQ(results[r][v].ray_opacity_sum, results[0][v].ray_opacity_sum) << "config " << r;
        }
}

void expect_termination_within_bound(const Volume& volume) {
    HistogramSettings settings;
    settings.ray_spacing = 3.0;
    TfTable tf = structured_tf(256);
    for (double& a : tf.alpha) a = std::min(1.0, a * 6.0);
    HistogramEngine engine(test::runtime(), volume);
    const ViewHistogram exact = engine.compute(tf, settings, {{20, 15}}).front();
    for (double ert : {1e-3, 1e-2, 0.05, 0.3}) {
        settings.ert = ert;
        const ViewHistogram cut = engine.compute(tf, settings, {{20, 15}}).front();
        EXPECT_EQ(cut.count, exact.count);
        EXPECT_GT(cut.terminated_rays, 0u) << "ert " << ert;
        EXPECT_DOUBLE_EQ(cut.ert_bound, ert * cut.terminated_rays);
        double dropped = 0.0;
        for (std::size_t b = 0; b < exact.visibility_sum.size(); ++b) {
            EXPECT_LE(cut.visibility_sum[b], exact.visibility_sum[b] + 1e-9);
            dropped += exact.visibility_sum[b] - cut.visibility_sum[b];
        }
        EXPECT_GE(dropped, -1e-9);
        EXPECT_LE(dropped, cut.ert_bound + 1e-9) << "ert " << ert;
        const ViewHistogram ref = reference_histogram(volume, tf, settings, {20, 15});
        EXPECT_NEAR(static_cast<double>(cut.terminated_rays), static_cast<double>(ref.terminated_rays),
                    0.01 * ref.terminated_rays + 2);
    }
}

TEST(KernelInvariants, BitwiseDeterministicAcrossWorkGroupSizesAndTiles) {
    expect_bitwise_deterministic(dataset("data/engine_crop.nhdr"));
}
TEST(DatasetsKernelInvariants, BitwiseDeterministicAcrossWorkGroupSizesAndTiles) {
    VISHIST_REQUIRE_DATASETS();
    expect_bitwise_deterministic(dataset("engine/engine.nhdr"));
}
TEST(KernelInvariants, EarlyTerminationStaysWithinItsBound) {
    expect_termination_within_bound(dataset("data/engine_crop.nhdr"));
}
TEST(DatasetsKernelInvariants, EarlyTerminationStaysWithinItsBound) {
    VISHIST_REQUIRE_DATASETS();
    expect_termination_within_bound(dataset("engine/engine.nhdr"));
}

TEST(KernelInvariants, DepthAndViewTablesMatchTheReference) {
    const Volume& volume = dataset("data/neghip.nhdr");
    HistogramSettings settings;
    settings.ray_spacing = 1.5;
    const TfTable base = structured_tf(256);
    HistogramEngine engine(test::runtime(), volume);
    const ViewGeometry g = make_view_geometry(volume, {0, 0}, settings.step, settings.ray_spacing);
    TfTable depth;
    depth.entries = 256;
    depth.rows = g.samples_per_ray / 2;  // rows past the last are clamped to it
    depth.row_kind = TfRows::PerSlice;
    for (int r = 0; r < depth.rows; ++r)
        for (int i = 0; i < 256; ++i) depth.alpha.push_back(base.alpha[i] * (0.2 + 0.8 * r / depth.rows));
    TfTable per_view;
    per_view.entries = 256;
    per_view.rows = 2;
    per_view.row_kind = TfRows::PerView;
    for (int r = 0; r < 2; ++r)
        for (int i = 0; i < 256; ++i) per_view.alpha.push_back(r == 0 ? base.alpha[i] : 1.0 - base.alpha[i]);
    const std::vector<View> views = {{0, 0}, {60, 20}, {120, 0}};
    for (const TfTable* tf : {&depth, &per_view}) {
        const auto kernel = engine.compute(*tf, settings, views);
        for (std::size_t v = 0; v < views.size(); ++v) {
            const ViewHistogram ref = reference_histogram(volume, *tf, settings, views[v], static_cast<int>(v));
            const Comparison c = compare(kernel[v], ref);
            EXPECT_LT(c.max_relative_mean, 1e-3) << "view " << v;
            EXPECT_NEAR(kernel[v].ray_opacity_sum, ref.ray_opacity_sum, 1e-4 * ref.ray_opacity_sum);
        }
    }
}

}  // namespace
}  // namespace vh

namespace vh {
namespace {

TEST(KernelInvariants, BinsThatDoNotDivideTheEntriesMatchTheReference) {
    const Volume& volume = dataset("data/headsq_quarter.nhdr");
    for (auto [bins, entries] : {std::pair{48, 256}, std::pair{32, 200}, std::pair{7, 7}}) {
        HistogramSettings settings;
        settings.ray_spacing = 3.0;
        settings.bins = bins;
        settings.tf_entries = entries;
        HistogramEngine engine(test::runtime(), volume);
        const TfTable tf = structured_tf(entries);
        const ViewHistogram kernel = engine.compute(tf, settings, {{15, 35}}).front();
        const ViewHistogram ref = reference_histogram(volume, tf, settings, {15, 35});
        const Comparison c = compare(kernel, ref);
        EXPECT_LT(c.max_relative_mean, 1e-3) << bins << " bins, " << entries << " entries";
        EXPECT_LE(c.max_count_difference, 4.0) << bins << " bins, " << entries << " entries";
    }
}

}  // namespace
}  // namespace vh

namespace vh {
namespace {

void expect_table_like_arithmetic(const std::vector<std::string>& names) {
    for (const std::string& name : names) {
        const Volume& volume = dataset(name);
        HistogramSettings settings;
        settings.ray_spacing = 3.0;
        settings.interpolation = Interpolation::Nearest;
        for (auto [bins, entries] : {std::pair{32, 256}, std::pair{48, 100}}) {
            settings.bins = bins;
            settings.tf_entries = entries;
            KernelConfig with_table = default_kernel_config(test::runtime().info().type), without = with_table;
            with_table.class_table = true;
            without.class_table = false;
            HistogramEngine a(test::runtime(), volume, with_table), b(test::runtime(), volume, without);
            const TfTable tf = structured_tf(entries);
            const auto ha = a.compute(tf, settings, {{25, 40}}).front(), hb = b.compute(tf, settings, {{25, 40}}).front();
            EXPECT_EQ(ha.count, hb.count) << name << " " << bins;
            EXPECT_EQ(ha.visibility_sum, hb.visibility_sum) << name << " " << bins;
        }
    }
}

TEST(KernelInvariants, ValueTableClassifiesLikeTheArithmetic) {
    expect_table_like_arithmetic({"data/headsq_quarter.nhdr", "data/neghip.nhdr"});
}
TEST(DatasetsKernelInvariants, ValueTableClassifiesLikeTheArithmetic) {
    VISHIST_REQUIRE_DATASETS();
    expect_table_like_arithmetic({"cthead/CThead.nhdr"});
}

}  // namespace
}  // namespace vh

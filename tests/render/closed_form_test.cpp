// The closed forms of docs/semantics.md on the OpenCL kernel: slab and two-layer scenes at extreme opacity, length, step.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "render/cpu_reference.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

constexpr double kAbsolute = 1.0 / (1ull << 47);

// Settings whose ray grid is 9 x 9 with only the central ray crossing a thin volume along z (view yaw = pitch = 0).
HistogramSettings single_ray_settings(const Volume& volume, double step) {
    HistogramSettings s;
    s.step = step;
    const double ex = volume.dims[0] * volume.spacing[0], ey = volume.dims[1] * volume.spacing[1],
                 ez = volume.dims[2] * volume.spacing[2];
    const double radius = std::sqrt(ex * ex + ey * ey + ez * ez) / 2.0;
    const double min_spacing = std::min({volume.spacing[0], volume.spacing[1], volume.spacing[2]});
    s.ray_spacing = 2.0 * radius / 8.5 / min_spacing;  // W = ceil(8.5) = 9, ray 4 at the centre
    return s;
}

// Samples of the central ray inside z in [-Ez/2, Ez/2]: k with -Ez/2 <= -r + (k + 1/2) step <= Ez/2.
long samples_through(const Volume& volume, double step_world) {
    const double ex = volume.dims[0] * volume.spacing[0], ey = volume.dims[1] * volume.spacing[1],
                 ez = volume.dims[2] * volume.spacing[2];
    const double r = std::sqrt(ex * ex + ey * ey + ez * ez) / 2.0;
    const long first = static_cast<long>(std::ceil((r - ez / 2) / step_world - 0.5));
    const long last = static_cast<long>(std::floor((r + ez / 2) / step_world - 0.5));
    return last - first + 1;
}

struct SlabCase {
    double alpha;
    std::int64_t length;  // voxels along z
    double step;
};

class SlabTest : public ::testing::TestWithParam<SlabCase> {};

TEST_P(SlabTest, MeanVisibilityIsClosedForm) {
    const SlabCase c = GetParam();
    const Volume volume = test::constant_volume({2, 2, c.length}, 7.0);
    HistogramSettings settings = single_ray_settings(volume, c.step);
    settings.bins = 4;
    settings.tf_entries = 16;
    TfTable tf;
    tf.entries = 16;
    tf.alpha.assign(16, 0.0);
    tf.alpha[0] = c.alpha;  // constant volume: lo == hi, so x = 0 and every sample uses entry 0, bin 0
    const long n = samples_through(volume, c.step);
    ASSERT_GT(n, 0);
    // 1 - (1 - a~)^n with a~ = 1 - (1-a)^step: (1-a)^(step n), evaluated stably.
    const double ray_visibility = c.alpha == 1.0 ? 1.0 : -std::expm1(c.step * n * std::log1p(-c.alpha));
    const double expected_mean = ray_visibility / n;

    for (bool use_double : {true, false}) {
        KernelConfig config;
        config.double_accumulation = use_double;
        HistogramEngine engine(test::runtime(), volume, config);
        const ViewHistogram h = engine.compute(tf, settings, {{0.0, 0.0}}).front();
        // Every ray that hits crosses the whole z extent, so counts are a multiple of n (one ray for long slabs).
        ASSERT_GT(h.count[0], 0u);
        ASSERT_EQ(h.count[0] % n, 0u);
        const double rays_hit = static_cast<double>(h.count[0] / n);
        for (int b = 1; b < settings.bins; ++b) EXPECT_EQ(h.count[b], 0u);
        // Stated tolerances: double accumulation 1e-9 relative; float accumulation (Kahan-compensated) 2e-6 + n * 2e-10
        // relative (T, the run sum and the opacity are float; docs/accuracy.md gives the measured errors).
        // Fixed-point accumulation adds at most 2^-(s+1) per run and per ray (s = 48 here): kAbsolute.
        const double tol = use_double ? 1e-9 : 2e-6 + n * 2e-10;
        std::printf("[ stats    ] slab alpha %.9g n %ld step %g %s: relative error of M %.3g\n", c.alpha, n, c.step,
                    use_double ? "double" : "float", std::abs(h.visibility[0] - expected_mean) / expected_mean);
        EXPECT_NEAR(h.visibility[0], expected_mean, tol * expected_mean + kAbsolute / n)
            << "alpha " << c.alpha << " n " << n << " step " << c.step << (use_double ? " double" : " float");
        EXPECT_NEAR(h.ray_opacity_sum, rays_hit * ray_visibility, tol * rays_hit * ray_visibility + kAbsolute * rays_hit);
    }
}

INSTANTIATE_TEST_SUITE_P(
    Extremes, SlabTest,
    ::testing::Values(SlabCase{1.0, 1, 1.0}, SlabCase{1.0, 1000, 1.0}, SlabCase{1.0, 64, 0.0625},
                      SlabCase{1e-7, 1, 1.0}, SlabCase{1e-7, 100000, 1.0}, SlabCase{1e-7, 100, 0.0625},
                      SlabCase{1e-7, 1000, 4.0}, SlabCase{1.0 - 1e-7, 1, 1.0}, SlabCase{1.0 - 1e-7, 100000, 1.0},
                      SlabCase{1.0 - 1e-7, 256, 0.0625}, SlabCase{1.0 - 1e-7, 64, 4.0}, SlabCase{0.5, 1000, 1.0},
                      SlabCase{0.01, 100000, 1.0}, SlabCase{0.01, 6250, 0.0625}, SlabCase{0.3, 400, 4.0},
                      SlabCase{0.02, 3000, 0.25}));

TEST(SlabTest, OpaqueSlabShowsOnlyTheFirstSample) {
    const Volume volume = test::constant_volume({2, 2, 50}, 3.0);
    HistogramSettings settings = single_ray_settings(volume, 1.0);
    TfTable tf;
    tf.entries = settings.tf_entries;
    tf.alpha.assign(tf.entries, 1.0);
    HistogramEngine engine(test::runtime(), volume);
    const ViewHistogram h = engine.compute(tf, settings, {{0.0, 0.0}}).front();
    const long n = samples_through(volume, 1.0);
    EXPECT_DOUBLE_EQ(h.visibility[0], 1.0 / n);
    EXPECT_DOUBLE_EQ(h.visibility_sum[0], 1.0);
}

TEST(SlabTest, AnisotropicSpacingUsesTheSmallestSpacingAsReferenceStep) {
    // Spacing (1, 1, 2.5): Δ0 = 1; the ray crosses Ez = 40 * 2.5 = 100 world units.
    const Volume volume = test::constant_volume({2, 2, 40}, 1.0, {1.0, 1.0, 2.5});
    for (double step : {0.0625, 0.5, 1.0, 4.0}) {
        HistogramSettings settings = single_ray_settings(volume, step);
        TfTable tf;
        tf.entries = settings.tf_entries;
        tf.alpha.assign(tf.entries, 0.0);
        tf.alpha[0] = 0.05;
        HistogramEngine engine(test::runtime(), volume);
        const ViewHistogram h = engine.compute(tf, settings, {{0.0, 0.0}}).front();
        const long n = samples_through(volume, step * 1.0);
        EXPECT_NEAR(static_cast<double>(n) * step, 100.0, step + 1e-9);
        ASSERT_EQ(h.count[0], static_cast<std::uint64_t>(n));
        const double expected = -std::expm1(step * n * std::log1p(-0.05)) / n;
        EXPECT_NEAR(h.visibility[0], expected, 1e-9 * expected + kAbsolute / n) << "step " << step;
    }
}

struct LayerCase {
    double front, back;
    double step;
};
class TwoLayerTest : public ::testing::TestWithParam<LayerCase> {};

TEST_P(TwoLayerTest, BackLayerIsAttenuatedByTheFront) {
    const LayerCase c = GetParam();
    Volume volume = test::constant_volume({2, 2, 200}, 0.0);
    for (std::int64_t k = 100; k < 200; ++k)
        for (int i = 0; i < 4; ++i) volume.data[static_cast<std::size_t>(k * 4 + i)] = std::byte{255};
    HistogramSettings settings = single_ray_settings(volume, c.step);
    settings.bins = 2;
    settings.tf_entries = 2;
    settings.interpolation = Interpolation::Nearest;
    TfTable tf;
    tf.entries = 2;
    tf.alpha = {c.front, c.back};
    HistogramEngine engine(test::runtime(), volume);
    const ViewHistogram h = engine.compute(tf, settings, {{0.0, 0.0}}).front();
    const double n1 = static_cast<double>(h.count[0]), n2 = static_cast<double>(h.count[1]);
    EXPECT_EQ(h.count[0] + h.count[1], static_cast<std::uint64_t>(samples_through(volume, c.step)));
    EXPECT_NEAR(n1 * c.step, 100.0, c.step);  // nearest sampling puts the layer edge halfway between voxel centres
    auto pow_stable = [](double keep_log, double exponent) { return std::exp(exponent * keep_log); };
    const double front_visible = c.front == 1.0 ? 1.0 : -std::expm1(c.step * n1 * std::log1p(-c.front));
    const double front_through = c.front == 1.0 ? 0.0 : pow_stable(std::log1p(-c.front), c.step * n1);
    const double back_visible = front_through * (c.back == 1.0 ? 1.0 : -std::expm1(c.step * n2 * std::log1p(-c.back)));
    EXPECT_NEAR(h.visibility_sum[0], front_visible, 1e-9 * front_visible + kAbsolute);
    EXPECT_NEAR(h.visibility_sum[1], back_visible, 1e-9 * back_visible + kAbsolute);
}

INSTANTIATE_TEST_SUITE_P(Layers, TwoLayerTest,
                         ::testing::Values(LayerCase{0.01, 0.5, 1.0}, LayerCase{1e-7, 1.0, 1.0},
                                           LayerCase{1.0 - 1e-7, 0.3, 1.0}, LayerCase{0.2, 0.2, 0.0625},
                                           LayerCase{0.05, 0.9, 4.0}, LayerCase{1.0, 0.5, 1.0}));

}  // namespace
}  // namespace vh

// The adjoint gradient kernel against the double CPU adjoint, central finite differences and closed forms.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/gradient.hpp"
#include "render/gradient_reference.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TfTable table_of(std::vector<double> alpha) {
    TfTable t;
    t.entries = static_cast<int>(alpha.size());
    t.alpha = std::move(alpha);
    return t;
}

// TFs that exercise the gradient: a smooth ramp, a random one, one with hard 0/1 entries, tiny opacities.
std::vector<std::pair<std::string, TfTable>> test_tfs(int entries) {
    std::mt19937_64 rng(5);
    std::vector<double> ramp(entries), random(entries), hard(entries), tiny(entries, 1e-7);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        ramp[i] = 0.1 * x;
        random[i] = 0.3 * ((rng() >> 11) * 0x1.0p-53);
        hard[i] = i % 5 == 0 ? 1.0 : (i % 5 == 1 ? 0.0 : 0.05 + 0.02 * (i % 3));
    }
    return {{"ramp", table_of(ramp)}, {"random", table_of(random)}, {"hard", table_of(hard)}, {"tiny", table_of(tiny)}};
}

std::vector<double> random_weights(int bins, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::vector<double> w(bins);
    for (double& x : w) x = 2.0 * ((rng() >> 11) * 0x1.0p-53) - 1.0;
    return w;
}

double max_abs(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

// Kernel = CPU adjoint (double, sample by sample) to 1e-9 of the largest entry, on two datasets, two views,
// four TFs and two step ratios.
TEST(Gradient, MatchesTheCpuAdjoint) {
    for (const char* name : {"data/engine_crop.nhdr", "data/neghip.nhdr"}) {
        const Volume volume = read_volume((test::project_dir() / name).string());
        HistogramEngine engine(test::runtime(), volume);
        for (double step : {1.0, 0.5}) {
            HistogramSettings settings;
            settings.ray_spacing = 3.0;
            settings.step = step;
            settings.bins = 24;  // N = 256 is not a multiple of 24: entries straddle bins
            HistogramGradient gradient(engine, settings, {View{20, -10}, View{0, 0}});
            const HostRuns runs = gradient.host_runs(0);
            const std::vector<double> w = random_weights(settings.bins, 3);
            for (const auto& [tf_name, tf] : test_tfs(settings.tf_entries)) {
                const std::vector<double> kernel = gradient.gradient_of_sums(tf, {w, std::vector<double>(w.size())});
                const std::vector<double> ref = reference_gradient(runs, tf, step, w);
                const double scale = max_abs(ref);
                ASSERT_GT(scale, 0.0) << name << " " << tf_name;
                double worst = 0.0;
                for (std::size_t e = 0; e < ref.size(); ++e) worst = std::max(worst, std::abs(kernel[e] - ref[e]) / scale);
                std::printf("%s step %g %s: max |kernel - CPU adjoint| / max|grad| = %.3g\n", name, step,
                            tf_name.c_str(), worst);
                for (std::size_t e = 0; e < ref.size(); ++e)
                    ASSERT_NEAR(kernel[e], ref[e], 1e-9 * scale) << name << " " << tf_name << " step " << step << " entry " << e;
                // Forward sums: the cached evaluation of the engine and the sample-by-sample reference.
                const ViewHistogram mine = gradient.evaluate(tf).front();
                const ViewHistogram cached = engine.compute_many({tf}, settings, View{20, -10}).front();
                const std::vector<double> ref_sums = reference_sums(runs, tf, step);
                for (int b = 0; b < settings.bins; ++b) {
                    EXPECT_NEAR(mine.visibility_sum[b], cached.visibility_sum[b],
                                1e-12 * cached.visibility_sum[b] + 2.0 * mine.count[b] * 0x1.0p-43);
                    EXPECT_NEAR(mine.visibility_sum[b], ref_sums[b], 1e-10 * ref_sums[b] + 2.0 * mine.count[b] * 0x1.0p-43);
                }
            }
        }
    }
}

// Central finite differences of L = sum_b w_b M_b through the full visibility kernel (engine.compute, no run cache),
// h = 1e-4; second-order one-sided differences where alpha is within h of 0 or 1. Tolerance 1e-5 of the largest
// gradient entry (the truncation error is O(h^2) and M is exact to 2^-44).
TEST(Gradient, AgreesWithFiniteDifferencesOfTheFullKernel) {
    struct Case {
        const char* volume;
        double spacing;
    };
    for (const Case& c : {Case{"data/engine_crop.nhdr", 2.0}, Case{"data/headsq_quarter.nhdr", 2.0}, Case{"data/neghip.nhdr", 2.0}}) {
        const Volume volume = read_volume((test::project_dir() / c.volume).string());
        HistogramEngine engine(test::runtime(), volume);
        HistogramSettings settings;
        settings.ray_spacing = c.spacing;
        settings.bins = 16;
        settings.tf_entries = 64;
        const View view{30, 15};
        HistogramGradient gradient(engine, settings, {view});
        const std::vector<double> w = random_weights(settings.bins, 9);
        auto loss = [&](const TfTable& tf) {
            const ViewHistogram h = engine.compute(tf, settings, {view}).front();
            double l = 0.0;
            for (int b = 0; b < settings.bins; ++b) l += w[b] * h.visibility[b];
            return l;
        };
        for (const auto& [tf_name, tf] : test_tfs(settings.tf_entries)) {
            if (tf_name == "tiny") continue;  // covered by the extremes test (its FD is all truncation-free)
            const std::vector<double> adjoint = gradient.gradient_of_means(tf, {w});
            const double scale = max_abs(adjoint);
            ASSERT_GT(scale, 0.0);
            const double h = 1e-4;
            double worst = 0.0;
            for (int e = 1; e < settings.tf_entries; e += 7) {
                auto at = [&](double delta) {
                    TfTable t = tf;
                    t.alpha[e] += delta;
                    return loss(t);
                };
                double fd;
                if (tf.alpha[e] < h) fd = (-3 * at(0) + 4 * at(h) - at(2 * h)) / (2 * h);
                else if (tf.alpha[e] > 1 - h) fd = (3 * at(0) - 4 * at(-h) + at(-2 * h)) / (2 * h);
                else fd = (at(h) - at(-h)) / (2 * h);
                EXPECT_NEAR(adjoint[e], fd, 1e-5 * scale) << c.volume << " " << tf_name << " entry " << e;
                worst = std::max(worst, std::abs(adjoint[e] - fd) / scale);
            }
            std::printf("%s %s: max |adjoint - FD| / max|grad| = %.3g\n", c.volume, tf_name.c_str(), worst);
        }
    }
}

// One class along every ray (a constant volume): S = sum_rays (1 - (1 - alpha)^(s n)), so
// dS/dalpha = sum_rays s n (1 - alpha)^(s n - 1). Checked at alpha = 0, 1e-7, 0.3, 1 and for rays longer than a run
// (step 1/2000: n > 65535 samples split into several runs of the same class).
TEST(Gradient, ClosedFormsAtTheExtremes) {
    struct Case {
        std::array<std::int64_t, 3> dims;
        double step;
    };
    for (const Case& c : {Case{{6, 6, 40}, 1.0}, Case{{6, 6, 40}, 0.5}, Case{{6, 6, 40}, 2.0}, Case{{6, 6, 40}, 0.0005}}) {
        const Volume volume = test::constant_volume(c.dims, 7.0);
        HistogramEngine engine(test::runtime(), volume);
        HistogramSettings settings;
        settings.bins = 4;
        settings.tf_entries = 4;
        settings.step = c.step;
        const View view{0, 0};
        HistogramGradient gradient(engine, settings, {view});
        const HostRuns runs = gradient.host_runs(0);
        std::vector<std::uint64_t> per_ray;
        bool split = false;
        for (std::size_t ray = 0; ray + 1 < runs.offsets.size(); ++ray) {
            std::uint64_t n = 0;
            for (std::uint64_t r = runs.offsets[ray]; r < runs.offsets[ray + 1]; ++r) n += runs.runs[r] & 0xffffu;
            split = split || runs.offsets[ray + 1] - runs.offsets[ray] > 1;
            if (n) per_ray.push_back(n);
        }
        ASSERT_FALSE(per_ray.empty());
        if (c.step < 0.001) ASSERT_TRUE(split) << "the long rays must span several runs";
        for (double alpha : {0.0, 1e-7, 0.3, 1.0}) {
            const TfTable tf = table_of({alpha, 0.2, 0.2, 0.2});  // every sample is in entry 0, bin 0
            const std::vector<double> g = gradient.gradient_of_sums(tf, {{1.0, 0.0, 0.0, 0.0}});
            double expected = 0.0, sum = 0.0;
            for (std::uint64_t n : per_ray) {
                const double sn = c.step * static_cast<double>(n);
                if (alpha < 1.0) {
                    expected += sn * std::pow(1.0 - alpha, sn - 1.0);
                } else if (n == 1) {
                    // dS/dk = 1 at k = 0; dk/dalpha = -s (1 - alpha)^(s - 1) is infinite for s < 1 and taken at
                    // alpha = 1 - 1e-12 (gradient.hpp), 0 for s > 1.
                    expected += c.step == 1.0 ? 1.0 : (c.step < 1.0 ? c.step * std::pow(1.0 - (1.0 - 1e-12), c.step - 1.0) : 0.0);
                }
                sum += alpha >= 1.0 ? 1.0 : -std::expm1(sn * std::log1p(-alpha));
            }
            EXPECT_NEAR(g[0], expected, 1e-10 * expected + 1e-12) << "alpha " << alpha << " step " << c.step;
            for (int e = 1; e < 4; ++e) EXPECT_EQ(g[e], 0.0);
            const ViewHistogram h = gradient.evaluate(tf).front();
            EXPECT_NEAR(h.visibility_sum[0], sum, 1e-10 * sum + per_ray.size() * 0x1.0p-40) << "alpha " << alpha;
        }
    }
}

TEST(Gradient, IsDeterministicAndAddsOverViews) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    HistogramEngine engine(test::runtime(), volume);
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    const std::vector<View> views{{0, 0}, {45, 10}, {90, -30}};
    HistogramGradient all(engine, settings, views);
    const TfTable tf = test_tfs(settings.tf_entries)[1].second;
    std::vector<std::vector<double>> w;
    for (unsigned v = 0; v < views.size(); ++v) w.push_back(random_weights(settings.bins, 20 + v));
    const std::vector<double> first = all.gradient_of_sums(tf, w), again = all.gradient_of_sums(tf, w);
    EXPECT_EQ(first, again);  // bitwise
    std::vector<double> summed(first.size(), 0.0);
    for (std::size_t v = 0; v < views.size(); ++v) {
        HistogramGradient one(engine, settings, {views[v]});
        const std::vector<double> g = one.gradient_of_sums(tf, {w[v]});
        for (std::size_t e = 0; e < g.size(); ++e) summed[e] += g[e];
    }
    const double scale = max_abs(summed);
    for (std::size_t e = 0; e < summed.size(); ++e) EXPECT_NEAR(first[e], summed[e], 1e-12 * scale);
    // The per-view histograms equal the engine's.
    const auto hs = all.evaluate(tf);
    for (std::size_t v = 0; v < views.size(); ++v) {
        const ViewHistogram full = engine.compute(tf, settings, {views[v]}).front();
        EXPECT_EQ(hs[v].count, full.count);
        for (int b = 0; b < settings.bins; ++b)
            EXPECT_NEAR(hs[v].visibility[b], full.visibility[b], 1e-12 * full.visibility[b] + 0x1.0p-42);
    }
}

// The 32-bit pair ids (taken for caches of more than 65536 distinct (class, length) pairs) give the same bits as the
// 16-bit ones.
TEST(Gradient, WidePairIdsGiveTheSameBits) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    HistogramEngine engine(test::runtime(), volume);
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    const std::vector<View> views{{0, 0}, {45, 10}};
    HistogramGradient narrow(engine, settings, views), wide(engine, settings, views, true);
    const TfTable tf = test_tfs(settings.tf_entries)[1].second;
    const std::vector<std::vector<double>> w{random_weights(settings.bins, 31), random_weights(settings.bins, 32)};
    EXPECT_EQ(narrow.gradient_of_sums(tf, w), wide.gradient_of_sums(tf, w));
    const auto a = narrow.evaluate(tf), b = wide.evaluate(tf);
    for (std::size_t v = 0; v < views.size(); ++v) {
        EXPECT_EQ(a[v].visibility_sum, b[v].visibility_sum);
        EXPECT_EQ(a[v].ray_opacity_sum, b[v].ray_opacity_sum);
    }
}

}  // namespace
}  // namespace vh

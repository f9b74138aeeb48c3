// optimize --method gradient on the layered scene and on engine: increase, knots, budget, determinism, and the
// knot placement by hand.
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "search/gradient_method.hpp"
#include "search/search.hpp"
#include "search/search_scene.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TEST(GradientSearchTest, KnotsHoldTheIntervalTheStartAndFillTheWidestGaps) {
    // [0.75, 0.85] with 32 bins meets bins 24..27 = [0.75, 0.875); shoulders at 23/32 and 29/32.
    const std::vector<double> k = control_positions({0.0, 0.3, 1.0}, {0.75, 0.85}, 32, 256, 16);
    ASSERT_EQ(k.size(), 16u);
    EXPECT_TRUE(std::is_sorted(k.begin(), k.end()));
    for (double x : {0.0, 0.3, 1.0, 0.75, 0.85, 0.875, 23.0 / 32, 29.0 / 32})
        EXPECT_TRUE(std::find(k.begin(), k.end(), x) != k.end()) << x;
    for (std::size_t i = 1; i < k.size(); ++i) EXPECT_GE(k[i] - k[i - 1], 0.5 / 256);
    // The first fill splits the widest gap [0.3, 0.71875] at its midpoint.
    EXPECT_TRUE(std::find(k.begin(), k.end(), 0.5 * (0.3 + 23.0 / 32)) != k.end());
    // Many start points are thinned evenly; K = 4 keeps the interval's edges.
    std::vector<double> many;
    for (int i = 0; i <= 100; ++i) many.push_back(i / 100.0);
    EXPECT_EQ(control_positions(many, {0.75, 0.85}, 32, 256, 16).size(), 16u);
    const std::vector<double> four = control_positions({0.0, 1.0}, {0.5, 0.5}, 8, 16, 4);
    EXPECT_EQ(four.size(), 4u);
}

TEST(GradientSearchTest, LayeredSceneReachesTheIncreaseWithFewKnotsDeterministically) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q;
    q.method = SearchMethod::Gradient;
    q.settings = test::layered_settings();
    q.start = test::constant_table(16, 0.1);
    q.start_points = TransferFunction{{{0.0, 0.1}, {1.0, 0.1}}, {}, false, "start"};
    q.interval = test::layer_b();
    q.amount = {GoalKind::Scale, 2.0};
    parse_metric("l1", q.ga.metric);
    const SearchOutcome o = run_search(engine, q);
    ASSERT_TRUE(o.gradient.has_value());
    std::printf("gradient (scale 2): L1 %.6g -> %.6g, increase %.4g of %.4g, %zu knots, %d calls, %llu evaluations, %s\n",
                o.start_distance, o.result_distance, o.increase_reached.value_or(-1), o.increase_asked.value_or(-1),
                o.gradient->tf.opacity.size(), o.gradient->calls, static_cast<unsigned long long>(o.evaluations),
                o.gradient->stop_reason.c_str());
    EXPECT_NEAR(*o.increase_reached, 2.0, 0.03 * 2.0);
    // Doubling B is out of reach by B alone ((1 - (1 - a)^20) / 20 <= 0.05 against 2 x 0.0439): A must clear, so
    // the shape cannot match; it must not get worse.
    EXPECT_LE(o.result_distance, o.start_distance);
    EXPECT_LE(o.gradient->tf.opacity.size(), 16u);
    EXPECT_LE(o.evaluations, 120u);  // the start histogram + 3 per value-and-gradient call
    // The reported histogram is the result TF's, recomputed by the full kernel.
    const ViewHistogram full = engine.compute(sample_table(o.gradient->tf, 16, 0, 1), q.settings, {q.view}).front();
    for (int b = 0; b < q.settings.bins; ++b) EXPECT_NEAR(o.result_histogram[b], full.visibility[b], 1e-12);
    // Same inputs, same knots.
    const SearchOutcome again = run_search(engine, q);
    ASSERT_EQ(again.gradient->tf.opacity.size(), o.gradient->tf.opacity.size());
    for (std::size_t j = 0; j < o.gradient->tf.opacity.size(); ++j) {
        EXPECT_EQ(again.gradient->tf.opacity[j].x, o.gradient->tf.opacity[j].x);
        EXPECT_EQ(again.gradient->tf.opacity[j].alpha, o.gradient->tf.opacity[j].alpha);
    }
}

TEST(GradientSearchTest, FindsAKnownTfFromItsHistogram) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q;
    q.method = SearchMethod::Gradient;
    q.settings = test::layered_settings();
    q.start = test::constant_table(16, 0.1);
    q.start_points = TransferFunction{{{0.0, 0.1}, {1.0, 0.1}}, {}, false, "start"};
    q.interval = test::layer_b();
    TfTable answer = test::constant_table(16, 0.02);
    answer.alpha[7] = answer.alpha[8] = 0.3;
    q.goal = engine.compute(answer, q.settings, {View{}}).front().visibility;
    for (const char* metric : {"l1", "l2", "emd-hat"}) {
        parse_metric(metric, q.ga.metric);
        const SearchOutcome o = run_search(engine, q);
        std::printf("gradient (known TF, %s): distance %.6g -> %.6g, increase %.4g of %.4g, %d calls\n", metric,
                    o.start_distance, o.result_distance, o.increase_reached.value_or(-1), o.increase_asked.value_or(-1),
                    o.gradient->calls);
        EXPECT_LT(o.result_distance, 0.1 * o.start_distance) << metric;
        EXPECT_NEAR(*o.increase_reached, *o.increase_asked, 0.03 * *o.increase_asked) << metric;
    }
}

TEST(GradientSearchTest, RejectsMetricsItCannotDifferentiateAndBadOptions) {
    DistanceOptions emd;
    EXPECT_THROW(gradient_loss_for(emd), UsageError);
    GradientOptions o;
    o.max_control_points = 1;
    EXPECT_THROW(validate(o), UsageError);
    o = {};
    o.roughness = -1;
    EXPECT_THROW(validate(o), UsageError);
    o = {};
    o.algorithm = "bfgs";
    EXPECT_THROW(validate(o), UsageError);
    o = {};
    o.max_evaluations = 2;
    EXPECT_THROW(validate(o), UsageError);
}

}  // namespace
}  // namespace vh

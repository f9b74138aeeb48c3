// Depth heuristic: slice weights by hand, the 2D table it builds, slice counts (kernel vs CPU), and a run.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "render/cpu_reference.hpp"
#include "render/histogram_engine.hpp"
#include "render/view_geometry.hpp"
#include "search/depth_heuristic.hpp"
#include "search/search.hpp"
#include "render/slice_counts.hpp"
#include "search/search_scene.hpp"
#include "support/cl_fixture.hpp"

namespace vh {
namespace {

// Measured (docs/search.md): increase 1.999 of 2; known TF: distance 2.2266 -> 2.1323, increase 6.246 of 6.246.
constexpr double kIncreaseToleranceScale = 0.02;
constexpr double kDistanceShareKnown = 0.97;
constexpr double kIncreaseShareKnown = 0.01;

TEST(DepthHeuristicTest, WeightsMatchAHandComputation) {
    // n = 0 2 3 0 5: c_0 = 10; behind slice k: 10, 8, 5, 5, 0, so w = 1 - c_k/c_0 = 0, .2, .5, .5, 1.
    const std::vector<double> w = depth_weights({0, 2, 3, 0, 5});
    ASSERT_EQ(w.size(), 5u);
    EXPECT_DOUBLE_EQ(w[0], 0.0);
    EXPECT_DOUBLE_EQ(w[1], 0.2);
    EXPECT_DOUBLE_EQ(w[2], 0.5);
    EXPECT_DOUBLE_EQ(w[3], 0.5);
    EXPECT_DOUBLE_EQ(w[4], 1.0);
    // Samples in slice 0 count too: n = 4 0 4 gives c_0 = 8, behind = 4, 4, 0.
    EXPECT_EQ(depth_weights({4, 0, 4}), (std::vector<double>{0.5, 0.5, 1.0}));
    EXPECT_EQ(depth_weights({0, 0, 0}), (std::vector<double>{1.0, 1.0, 1.0}));  // nothing to uncover
}

TEST(DepthHeuristicTest, TableRaisesTheIntervalAndWeighsTheOthersBySlice) {
    TfTable start;
    start.entries = 4;
    start.alpha = {0.2, 0.4, 0.6, 0.8};
    // Entries of 4: [0,.25) [.25,.5) [.5,.75) [.75,1]; the interval [0.3, 0.4] meets entry 1 only.
    const HeuristicResult h = depth_heuristic(start, {0.3, 0.4}, 2.0, {0, 2, 3, 0, 5}, true);
    ASSERT_EQ(h.table.rows, 5);
    EXPECT_EQ(h.table.row_kind, TfRows::PerSlice);
    const double w[5] = {0.0, 0.2, 0.5, 0.5, 1.0};
    for (int k = 0; k < 5; ++k) {
        EXPECT_DOUBLE_EQ(h.table.at(k, 1), 0.8) << k;  // 2 * 0.4 in every slice
        EXPECT_DOUBLE_EQ(h.table.at(k, 0), 0.2 * w[k]) << k;
        EXPECT_DOUBLE_EQ(h.table.at(k, 2), 0.6 * w[k]) << k;
        EXPECT_DOUBLE_EQ(h.table.at(k, 3), 0.8 * w[k]) << k;
    }
    // A factor that overflows clamps at 1; asking for less with a factor < 1 lowers the interval and raises the
    // others by 1/factor, flat in depth.
    EXPECT_DOUBLE_EQ(depth_heuristic(start, {0.3, 0.4}, 4.0, {1, 1}, true).table.at(0, 1), 1.0);
    const HeuristicResult less = depth_heuristic(start, {0.3, 0.4}, 0.5, {1, 1}, false);
    for (int k = 0; k < 2; ++k) {
        EXPECT_DOUBLE_EQ(less.table.at(k, 1), 0.2);
        EXPECT_DOUBLE_EQ(less.table.at(k, 0), 0.4);
        EXPECT_DOUBLE_EQ(less.table.at(k, 2), 1.0);
    }
    EXPECT_THROW(depth_heuristic(start, {0.3, 0.4}, -1.0, {1}, true), UsageError);
    EXPECT_THROW(depth_heuristic(start, {0.3, 0.4}, NAN, {1}, true), UsageError);
    EXPECT_THROW(depth_heuristic(start, {0.3, 0.4}, 2.0, {}, true), UsageError);
}

TEST(SliceCountsTest, KernelMatchesTheCpuReferenceAndTheHistogramCounts) {
    // A volume with structure in every direction, several views, trilinear and nearest.
    Volume volume = test::constant_volume({12, 10, 9}, 0.0);
    for (std::int64_t z = 0; z < 9; ++z)
        for (std::int64_t y = 0; y < 10; ++y)
            for (std::int64_t x = 0; x < 12; ++x)
                volume.data[static_cast<std::size_t>((z * 10 + y) * 12 + x)] =
                    std::byte{static_cast<unsigned char>((x * 37 + y * 11 + z * 53) % 256)};
    HistogramEngine engine(test::runtime(), volume);
    for (Interpolation interpolation : {Interpolation::Nearest, Interpolation::Trilinear})
        for (View view : {View{0, 0}, View{30, 0}, View{90, 45}, View{200, -20}}) {
            HistogramSettings s;
            s.bins = 16;
            s.interpolation = interpolation;
            s.ray_spacing = 0.5;
            const Interval interval{0.3, 0.6};
            HistogramEngine engine(test::runtime(), volume);
            const std::vector<std::uint64_t> gpu = slice_counts(engine, s, view, interval);
            const std::vector<std::uint64_t> cpu = reference_slice_counts(volume, s, view, interval);
            ASSERT_EQ(gpu.size(), cpu.size());
            std::uint64_t total = 0, cpu_total = 0, differ = 0;
            for (std::size_t k = 0; k < gpu.size(); ++k) {
                total += gpu[k];
                cpu_total += cpu[k];
                differ += gpu[k] > cpu[k] ? gpu[k] - cpu[k] : cpu[k] - gpu[k];
            }
            ASSERT_GT(total, 1000u);
            // Nearest sampling is exact; trilinear values in float may cross a bin edge in a few samples.
            if (interpolation == Interpolation::Nearest) EXPECT_EQ(gpu, cpu) << view.yaw;
            else EXPECT_LE(differ, total / 200) << view.yaw;
            // The kernel's total equals the visibility kernel's counts over the interval's bins, exactly.
            const ViewHistogram h = engine.compute(test::constant_table(s.tf_entries, 0.1), s, {view}).front();
            std::uint64_t in_bins = 0;
            for (int b : interval_bins(s.bins, interval)) in_bins += h.count[static_cast<std::size_t>(b)];
            EXPECT_EQ(total, in_bins) << view.yaw << " " << to_string(interpolation);
        }
}

TEST(DepthHeuristicTest, LayeredSceneUncoversTheMiddleLayer) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q;
    q.method = SearchMethod::Heuristic;
    q.settings = test::layered_settings();
    q.start = test::constant_table(16, 0.1);
    q.interval = test::layer_b();
    q.amount = {GoalKind::Scale, 3.0};
    q.heuristic_factor = 3.0;
    const SearchOutcome o = run_search(engine, q);
    // The ray: 20 samples of A, 20 of B, 20 of C (nearest sampling, step 1, yaw 0), 64 rays through the 8 x 8 face.
    const auto& w = o.heuristic->weights;
    const ViewGeometry g = make_view_geometry(volume, q.view, 1.0, 1.0);
    ASSERT_EQ(static_cast<int>(w.size()), g.samples_per_ray);
    std::uint64_t total = 0;
    for (std::uint64_t c : o.slice_counts) total += c;
    EXPECT_EQ(total, 64u * 20u);
    // Slices in front of B hide all of it (w = 0), slices behind it none (w = 1); inside B w rises by 1/20.
    int first_b = -1;
    for (std::size_t k = 0; k < o.slice_counts.size(); ++k)
        if (o.slice_counts[k] && first_b < 0) first_b = static_cast<int>(k);
    ASSERT_GT(first_b, 0);
    EXPECT_EQ(o.slice_counts[static_cast<std::size_t>(first_b)], 64u);
    EXPECT_DOUBLE_EQ(w[static_cast<std::size_t>(first_b - 1)], 0.0);
    for (int j = 0; j < 20; ++j) EXPECT_NEAR(w[static_cast<std::size_t>(first_b + j)], (j + 1) / 20.0, 1e-15) << j;
    EXPECT_DOUBLE_EQ(w.back(), 1.0);
    // So layer A is transparent and B has opacity 0.3: its ray visibility is 1 - 0.7^20, against 0.9^20 (1 - 0.9^20)
    // at the start; C keeps 0.1 behind B.
    const double start_b = std::pow(0.9, 20) * (1 - std::pow(0.9, 20)), result_b = 1 - std::pow(0.7, 20);
    ASSERT_TRUE(o.increase_reached.has_value());
    EXPECT_NEAR(*o.increase_reached, result_b / start_b, 1e-9 * result_b / start_b);
    EXPECT_NEAR(*o.increase_asked, 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(o.result_histogram[0], 0.0);  // A shows nothing
    EXPECT_EQ(o.evaluations, 2u);                  // the start and the one factor
    // The same weights from the CPU reference of the counts.
    EXPECT_EQ(o.slice_counts, reference_slice_counts(volume, q.settings, q.view, q.interval));
}

TEST(DepthHeuristicTest, ChosenFactorReachesTheIncreaseAndLowersTheDistance) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q;
    q.method = SearchMethod::Heuristic;
    q.settings = test::layered_settings();
    q.start = test::constant_table(16, 0.1);
    q.interval = test::layer_b();
    // Goal 1: twice the start's visibility on B.
    q.amount = {GoalKind::Scale, 2.0};
    SearchOutcome o = run_search(engine, q);
    std::printf("heuristic (scale 2): distance %.6g -> %.6g, increase %.4g of %.4g, factor %.4g, %llu evaluations\n",
                o.start_distance, o.result_distance, o.increase_reached.value_or(-1), o.increase_asked.value_or(-1),
                o.heuristic->factor, static_cast<unsigned long long>(o.evaluations));
    const std::size_t grid = kHeuristicGridHigh - kHeuristicGridLow + 1;
    EXPECT_EQ(o.heuristic_candidates.size(), grid + kHeuristicBisections);
    EXPECT_EQ(o.evaluations, 1 + grid + kHeuristicBisections);
    EXPECT_DOUBLE_EQ(o.start_distance, 0.0);  // partial-matching EMD: M lies under 2 M bin by bin
    EXPECT_GT(o.result_distance, 1.0);        // and the heuristic's shape is worse: A vanishes, B grows
    EXPECT_NEAR(*o.increase_reached, 2.0, kIncreaseToleranceScale);
    // Goal 2: the histogram of a known TF (0.02, with 0.3 on B).
    TfTable answer = test::constant_table(16, 0.02);
    answer.alpha[7] = answer.alpha[8] = 0.3;
    q.goal = engine.compute(answer, q.settings, {View{}}).front().visibility;
    o = run_search(engine, q);
    std::printf("heuristic (known TF): distance %.6g -> %.6g, increase %.4g of %.4g, factor %.4g\n", o.start_distance,
                o.result_distance, o.increase_reached.value_or(-1), o.increase_asked.value_or(-1), o.heuristic->factor);
    EXPECT_LT(o.result_distance, kDistanceShareKnown * o.start_distance);
    EXPECT_NEAR(*o.increase_reached, *o.increase_asked, kIncreaseShareKnown * *o.increase_asked);
}

}  // namespace
}  // namespace vh

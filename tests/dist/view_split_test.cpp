// The split of views and TF batches across ranks: blocks cover every item once in order, histograms survive the
// byte round trip, and the blocks computed apart and concatenated equal one process bit for bit.
#include <gtest/gtest.h>

#include "dist/view_split.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

void expect_same(const ViewHistogram& a, const ViewHistogram& b, const std::string& what) {
    EXPECT_EQ(a.view.yaw, b.view.yaw) << what;
    EXPECT_EQ(a.view.pitch, b.view.pitch) << what;
    EXPECT_EQ(a.visibility, b.visibility) << what;
    EXPECT_EQ(a.visibility_sum, b.visibility_sum) << what;
    EXPECT_EQ(a.count, b.count) << what;
    EXPECT_EQ(a.ray_opacity_sum, b.ray_opacity_sum) << what;
    EXPECT_EQ(a.terminated_rays, b.terminated_rays) << what;
    EXPECT_EQ(a.ert_bound, b.ert_bound) << what;
}

TEST(ViewSplit, BlocksAreContiguousCoverEveryItemOnceAndDifferByAtMostOne) {
    for (std::size_t count : {0u, 1u, 2u, 5u, 7u, 72u, 1000u})
        for (int ranks = 1; ranks <= 9; ++ranks) {
            std::size_t next = 0, smallest = count, largest = 0;
            for (int r = 0; r < ranks; ++r) {
                const auto [first, last] = dist::block(count, ranks, r);
                EXPECT_EQ(first, next) << count << " items, rank " << r << " of " << ranks;
                EXPECT_LE(first, last);
                smallest = std::min(smallest, last - first);
                largest = std::max(largest, last - first);
                next = last;
            }
            EXPECT_EQ(next, count);
            EXPECT_LE(largest - smallest, 1u);
        }
    // 72 views on 5 ranks: 14, 14, 15, 14, 15 (rank r starts at floor(72 r / 5)).
    EXPECT_EQ(dist::block(72, 5, 2), std::make_pair(std::size_t{28}, std::size_t{43}));
    EXPECT_THROW(dist::block(10, 3, 3), Error);
}

TEST(ViewSplit, HistogramsSurviveTheByteRoundTripBitForBit) {
    ViewHistogram a;
    a.view = {12.5, -30.0};
    a.visibility = {0.1, 1.0 / 3.0, 5e-324};
    a.visibility_sum = {1.5, 0.0, 2.0 / 7.0};
    a.count = {7, 0, std::uint64_t{1} << 60};
    a.ray_opacity_sum = 0.875;
    a.terminated_rays = 42;
    a.ert_bound = 0.42;
    ViewHistogram b;  // empty vectors
    const std::vector<ViewHistogram> in{a, b};
    const std::vector<std::byte> bytes = dist::serialize(in);
    const std::vector<ViewHistogram> out = dist::deserialize(bytes);
    ASSERT_EQ(out.size(), 2u);
    expect_same(out[0], a, "a");
    expect_same(out[1], b, "b");
    EXPECT_THROW(dist::deserialize(std::span(bytes).first(bytes.size() - 1)), Error);
}

TEST(ViewSplit, PerViewTablesKeepEachViewsRow) {
    TfTable tf;
    tf.entries = 2;
    tf.rows = 3;
    tf.row_kind = TfRows::PerView;
    tf.alpha = {0, 1, 2, 3, 4, 5};
    const TfTable part = dist::rows_for_views(tf, 1, 5);  // views 1..4: rows 1, 2, 2, 2
    EXPECT_EQ(part.rows, 4);
    EXPECT_EQ(part.alpha, (std::vector<double>{2, 3, 4, 5, 4, 5, 4, 5}));
    TfTable single = tf;
    single.row_kind = TfRows::Single;
    single.rows = 1;
    single.alpha = {0.5, 0.25};
    EXPECT_EQ(dist::rows_for_views(single, 3, 7).alpha, single.alpha);
}

// What each rank computes (its block) concatenated in rank order equals the one-process result, for every N: the
// invariant that makes `mpirun -np N` output byte-identical (the MPI runs themselves: MpiCli.*).
TEST(ViewSplit, BlocksComputedApartEqualOneProcessForEveryRankCount) {
    const Volume volume = read_volume((test::project_dir() / "data/engine_crop.nhdr").string());
    HistogramSettings settings;
    settings.bins = 32;
    settings.step = 1.5;
    settings.ray_spacing = 2.0;
    HistogramEngine engine(test::runtime(), volume);
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = sample_table(ramp_transfer_function(), settings.tf_entries, lo, hi);
    std::vector<View> views = view_sweep(7, 25.0);
    views.push_back({33.0, -61.0});  // oblique
    const std::vector<ViewHistogram> whole = engine.compute(table, settings, views);
    int argc = 1;
    char name[] = "test";
    char* args[] = {name, nullptr};
    char** argv = args;
    const dist::World world(argc, argv);  // not under mpirun: one process
    ASSERT_FALSE(world.uses_mpi());
    const std::vector<ViewHistogram> via = dist::compute_views(world, engine, table, settings, views);
    ASSERT_EQ(via.size(), views.size());
    for (std::size_t v = 0; v < views.size(); ++v) expect_same(via[v], whole[v], "one rank, view " + std::to_string(v));
    for (int ranks = 2; ranks <= 5; ++ranks) {
        std::vector<ViewHistogram> joined;
        for (int r = 0; r < ranks; ++r) {
            const auto [first, last] = dist::block(views.size(), ranks, r);
            if (first == last) continue;
            const std::vector<View> mine(views.begin() + first, views.begin() + last);
            const std::vector<std::byte> bytes = dist::serialize(engine.compute(table, settings, mine));
            for (ViewHistogram& h : dist::deserialize(bytes)) joined.push_back(std::move(h));
        }
        ASSERT_EQ(joined.size(), views.size());
        for (std::size_t v = 0; v < views.size(); ++v)
            expect_same(joined[v], whole[v], std::to_string(ranks) + " ranks, view " + std::to_string(v));
    }
}

// A GA generation split by TFs: each block of the population evaluated apart equals the whole batch.
TEST(ViewSplit, TfBlocksEvaluatedApartEqualTheWholeBatch) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    HistogramSettings settings;
    settings.bins = 24;
    settings.step = 2.0;
    settings.ray_spacing = 2.0;
    HistogramEngine engine(test::runtime(), volume);
    const auto [lo, hi] = engine.value_range(settings);
    std::vector<TfTable> tfs;
    for (int t = 0; t < 7; ++t) {
        TfTable table = sample_table(ramp_transfer_function(), settings.tf_entries, lo, hi);
        for (std::size_t e = 0; e < table.alpha.size(); ++e) table.alpha[e] *= 0.1 + 0.13 * ((t * 7 + e) % 9);
        for (double& a : table.alpha) a = std::min(a, 1.0);
        tfs.push_back(table);
    }
    const std::vector<View> views{{0.0, 0.0}, {40.0, 35.0}, {200.0, -70.0}};
    const auto whole = engine.compute_many_views(tfs, settings, views);
    int argc = 1;
    char name[] = "test";
    char* args[] = {name, nullptr};
    char** argv = args;
    const dist::World world(argc, argv);
    const std::uint64_t before = engine.evaluations();
    const auto via = dist::evaluate_batch(world, engine, tfs, settings, views);
    EXPECT_EQ(engine.evaluations() - before, tfs.size() * views.size());
    ASSERT_EQ(via.size(), tfs.size());
    for (int ranks = 1; ranks <= 4; ++ranks)
        for (int r = 0; r < ranks; ++r) {
            const auto [first, last] = dist::block(tfs.size(), ranks, r);
            const std::vector<TfTable> mine(tfs.begin() + first, tfs.begin() + last);
            if (mine.empty()) continue;
            const auto part = engine.compute_many_views(mine, settings, views);
            for (std::size_t t = 0; t < mine.size(); ++t)
                for (std::size_t v = 0; v < views.size(); ++v) {
                    const std::string what = std::to_string(ranks) + " ranks, TF " + std::to_string(first + t);
                    expect_same(part[t][v], whole[first + t][v], what);
                    expect_same(via[first + t][v], whole[first + t][v], what);
                }
        }
    const auto single = dist::evaluate_batch(world, engine, tfs, settings, {views[1]});
    for (std::size_t t = 0; t < tfs.size(); ++t) expect_same(single[t].at(0), whole[t][1], "one view");
}

}  // namespace
}  // namespace vh

// The GA and the heuristic accept every metric of `vishist distance`; their reported distances are that metric's.
#include <gtest/gtest.h>

#include "render/histogram_engine.hpp"
#include "search/search.hpp"
#include "search/search_scene.hpp"
#include "support/cl_fixture.hpp"

namespace vh {
namespace {

TEST(SearchMetrics, EveryMetricDrivesBothMethods) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    for (const char* name : {"emd", "emd-hat", "emd-hat:0.5", "l1", "l2", "lp:3", "intersection", "quadratic", "match"}) {
        for (SearchMethod method : {SearchMethod::Genetic, SearchMethod::Heuristic}) {
            SearchRequest q;
            q.method = method;
            q.settings = test::layered_settings();
            q.start = test::constant_table(16, 0.1);
            q.interval = test::layer_b();
            q.amount = {GoalKind::Scale, 2.0, {}};
            q.ga.generations = 3;
            parse_metric(name, q.ga.metric);
            const SearchOutcome o = run_search(engine, q);
            const std::string what = std::string(name) + " " + to_string(method);
            EXPECT_EQ(o.start_distance, distance(o.start_histogram, o.goal, q.ga.metric)) << what;
            EXPECT_EQ(o.result_distance, distance(o.result_histogram, o.goal, q.ga.metric)) << what;
            if (method == SearchMethod::Genetic) EXPECT_LE(o.result_distance, o.start_distance) << what;  // elite 1
            EXPECT_EQ(make_report(q, o, engine).metric, name) << what;
        }
    }
    // EMD-hat sees the scale goal (the seed's emd does not): start distance = (B-1) (F-1) (interval mass).
    SearchRequest q;
    q.settings = test::layered_settings();
    q.start = test::constant_table(16, 0.1);
    q.interval = test::layer_b();
    q.amount = {GoalKind::Scale, 2.0, {}};
    q.ga.generations = 1;
    parse_metric("emd-hat", q.ga.metric);
    const SearchOutcome o = run_search(engine, q);
    EXPECT_NEAR(o.start_distance, 7.0 * 1.0 * interval_mass(o.start_histogram, q.interval), 1e-12);
    EXPECT_GT(o.start_distance, 0.0);
    EXPECT_EQ(distance(o.start_histogram, o.goal, DistanceOptions{}), 0.0);
}

}  // namespace
}  // namespace vh

// Goals over several views (aggregate distance, pooled increase, the search on V views, the goal file) and curve
// goals (factor curve, curve files, derived interval).
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "render/histogram_engine.hpp"
#include "search/multi_view.hpp"
#include "search/search.hpp"
#include "search/search_scene.hpp"
#include "support/cl_fixture.hpp"

namespace vh {
namespace {

using Hist = std::vector<double>;

TEST(MultiView, AggregateDistanceByClosedForm) {
    DistanceOptions l1;
    l1.metric = Metric::L1;
    // Two views of 3 bins: L1 distances 1 and 3.
    const Hist h{1, 0, 0, 0, 0, 0}, g{0, 0, 0, 1, 1, 1};
    std::vector<double> per;
    EXPECT_DOUBLE_EQ(multi_view_distance(h, Hist{1, 1, 0, 0, 0, 0}, 2, l1, Aggregate::Mean), 0.5);
    EXPECT_DOUBLE_EQ(multi_view_distance(h, g, 2, l1, Aggregate::Mean, &per), 2.0);
    EXPECT_EQ(per, (std::vector<double>{1.0, 3.0}));
    EXPECT_DOUBLE_EQ(multi_view_distance(h, g, 2, l1, Aggregate::Max), 3.0);
    // One view: the plain distance, for every metric.
    DistanceOptions hat;
    parse_metric("emd-hat", hat);
    EXPECT_EQ(multi_view_distance(h, g, 1, hat, Aggregate::Max), distance(h, g, hat));
    EXPECT_THROW(multi_view_distance(h, g, 4, l1, Aggregate::Mean), UsageError);   // 6 bins do not split in 4
    EXPECT_THROW(multi_view_distance(h, Hist{1}, 1, l1, Aggregate::Mean), UsageError);
    // Pooled increase: (2 + 6) / (1 + 3) on bin 1 of each view.
    const Interval mid{0.4, 0.6};
    EXPECT_DOUBLE_EQ(*multi_view_increase(Hist{0, 2, 0, 0, 6, 0}, Hist{5, 1, 5, 5, 3, 5}, 2, mid), 2.0);
    EXPECT_FALSE(multi_view_increase(Hist{0, 2, 0, 0, 6, 0}, Hist{5, 0, 5, 5, 0, 5}, 2, mid).has_value());
    EXPECT_EQ(parse_aggregate("max"), Aggregate::Max);
    EXPECT_THROW(parse_aggregate("median"), UsageError);
}

SearchRequest layered_request(SearchMethod method) {
    SearchRequest q;
    q.method = method;
    q.settings = test::layered_settings();
    q.start = test::constant_table(16, 0.1);
    q.interval = test::layer_b();
    q.amount = {GoalKind::Scale, 2.0, {}};
    q.ga.seed = 5;
    q.ga.generations = 4;
    parse_metric("emd-hat", q.ga.metric);
    return q;
}

// V copies of one view: every per-view distance is the single view's, so mean and max are too (exactly, for V a
// power of two), and the search takes the same path (same draws, same choices): the same TF, histogram, distances.
TEST(MultiViewSearch, CopiesOfOneViewGiveTheSingleViewResult) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    for (SearchMethod method : {SearchMethod::Genetic, SearchMethod::Heuristic}) {
        for (Aggregate aggregate : {Aggregate::Mean, Aggregate::Max}) {
            SearchRequest single = layered_request(method);
            single.view = {30, 10};
            const SearchOutcome one = run_search(engine, single);
            SearchRequest multi = single;
            multi.views = {single.view, single.view, single.view, single.view};
            multi.aggregate = aggregate;
            const SearchOutcome four = run_search(engine, multi);
            const std::string what = to_string(method) + " " + to_string(aggregate);
            EXPECT_EQ(four.result.alpha, one.result.alpha) << what;
            EXPECT_EQ(four.result.rows, one.result.rows) << what;
            EXPECT_EQ(four.start_distance, one.start_distance) << what;
            EXPECT_EQ(four.result_distance, one.result_distance) << what;
            EXPECT_DOUBLE_EQ(*four.increase_reached, *one.increase_reached) << what;
            ASSERT_EQ(four.view_result.size(), 4u);
            for (const Hist& h : four.view_result) EXPECT_EQ(h, one.result_histogram) << what;
            EXPECT_EQ(four.evaluations, 4 * one.evaluations) << what;  // a histogram per view
        }
    }
}

TEST(MultiViewSearch, TwoViewsLowerTheMeanAndReportEachView) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q = layered_request(SearchMethod::Genetic);
    q.views = {{0, 0}, {90, 45}};
    q.ga.generations = 6;
    const SearchOutcome o = run_search(engine, q);
    ASSERT_EQ(o.view_start_distance.size(), 2u);
    EXPECT_DOUBLE_EQ(o.start_distance, (o.view_start_distance[0] + o.view_start_distance[1]) / 2);
    EXPECT_DOUBLE_EQ(o.result_distance, (o.view_result_distance[0] + o.view_result_distance[1]) / 2);
    EXPECT_LT(o.result_distance, 0.8 * o.start_distance);
    // Each view's result is that view's histogram of the result TF, computed afresh.
    for (std::size_t v = 0; v < 2; ++v) {
        const Hist fresh = engine.compute(o.result, q.settings, {q.views[v]}).front().visibility;
        for (std::size_t b = 0; b < fresh.size(); ++b)
            EXPECT_NEAR(o.view_result[v][b], fresh[b], 1e-9 * fresh[b] + 1e-12);
    }
    const SearchReport r = make_report(q, o, engine);
    ASSERT_EQ(r.extra.at("views").size(), 2u);
    EXPECT_EQ(r.extra.at("aggregate"), "mean");
    EXPECT_EQ(r.extra.at("views")[1].at("yaw"), 90.0);
    // A given goal with the wrong number of views is refused.
    q.view_goals = {o.view_goal[0]};
    EXPECT_THROW(run_search(engine, q), UsageError);
}

TEST(CurveGoal, FactorIsPiecewiseLinearWithEndValues) {
    const std::vector<CurvePoint> c{{0.2, 1.0}, {0.5, 3.0}, {0.5, 0.5}, {1.0, 1.5}};
    EXPECT_DOUBLE_EQ(curve_factor(c, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(curve_factor(c, 0.35), 2.0);
    EXPECT_DOUBLE_EQ(curve_factor(c, 0.5), 0.5);  // a step: the last point at x wins
    EXPECT_DOUBLE_EQ(curve_factor(c, 0.75), 1.0);
    EXPECT_DOUBLE_EQ(curve_factor(c, 2.0), 1.5);
    // goal_b = f((b + 1/2) / B) M_b: B = 4, centres 0.125 0.375 0.625 0.875.
    const Hist m{1, 1, 2, 4};
    const Hist g = make_goal(m, {0, 1}, {GoalKind::Curve, 1.0, c});
    EXPECT_DOUBLE_EQ(g[0], 1.0);
    EXPECT_DOUBLE_EQ(g[1], 1.0 + 2.0 * (0.375 - 0.2) / 0.3);
    EXPECT_DOUBLE_EQ(g[2], 2.0 * (0.5 + (0.625 - 0.5) / 0.5 * 1.0));
    EXPECT_DOUBLE_EQ(g[3], 4.0 * (0.5 + (0.875 - 0.5) / 0.5 * 1.0));
    // The derived interval is the hull of the bins whose factor is not 1.
    const std::vector<CurvePoint> bump{{0.4, 1.0}, {0.5, 2.0}, {0.6, 1.0}};
    EXPECT_EQ(interval_bins(10, curve_interval(bump, 10)), (std::vector<int>{4, 5}));
    EXPECT_EQ(interval_bins(4, curve_interval({{0.0, 1.0}}, 4)), (std::vector<int>{0, 1, 2, 3}));
    EXPECT_THROW(validate(GoalAmount{GoalKind::Curve, 1.0, {}}), UsageError);
    EXPECT_THROW(validate(GoalAmount{GoalKind::Curve, 1.0, {{0.5, 1.0}, {0.4, 1.0}}}), UsageError);
    EXPECT_THROW(validate(GoalAmount{GoalKind::Curve, 1.0, {{0.5, -1.0}}}), UsageError);
    EXPECT_THROW(validate(GoalAmount{GoalKind::Curve, 1.0, {{1.5, 1.0}}}), UsageError);
}

TEST(CurveGoal, CurveFilesInJsonAndCsv) {
    const auto dir = test::temp_dir("curve");
    test::write_file(dir / "c.json", "[[0, 1], [0.5, 2.5], [1, 1]]");
    test::write_file(dir / "o.json", R"({"points": [[0.25, 0.5]]})");
    test::write_file(dir / "c.csv", "x,factor\n# a bump\n0,1\n0.5, 2.5\r\n1,1\n");
    const auto json_curve = read_curve_file((dir / "c.json").string());
    const auto csv_curve = read_curve_file((dir / "c.csv").string());
    ASSERT_EQ(json_curve.size(), 3u);
    ASSERT_EQ(csv_curve.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(json_curve[i].x, csv_curve[i].x);
        EXPECT_EQ(json_curve[i].factor, csv_curve[i].factor);
    }
    EXPECT_EQ(read_curve_file((dir / "o.json").string()).front().factor, 0.5);
    auto message = [&](const std::string& name, const std::string& text) {
        test::write_file(dir / name, text);
        try {
            read_curve_file((dir / name).string());
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("bad1.json", "[[0, 1], [0.5]]").find("[x, factor]"), std::string::npos);
    EXPECT_NE(message("bad2.json", "[[0.6, 1], [0.5, 1]]").find("ascending"), std::string::npos);
    EXPECT_NE(message("bad3.csv", "0,1\n0.5,abc\n").find("line 2"), std::string::npos);
    EXPECT_NE(message("bad4.csv", "x,f\n").find("no control points"), std::string::npos);
    EXPECT_NE(message("bad5.json", "[[0, -2]]").find(">= 0"), std::string::npos);
    EXPECT_NE(message("bad6.json", "[[0, 1]").find("JSON"), std::string::npos);
    EXPECT_NE(message("bad6.json", "[[0, 1]").find("bad6.json"), std::string::npos);
    EXPECT_THROW(read_curve_file((dir / "missing.csv").string()), InputError);
}

TEST(MultiViewGoalFile, RoundTripsAndReadsSingleViewFilesAsOneView) {
    const auto dir = test::temp_dir("mvgoal");
    GoalFile g;
    g.interval = {0.2, 0.9};
    g.amount = {GoalKind::Curve, 1.0, {{0.0, 1.0}, {1.0, 2.0}}};
    for (int v = 0; v < 3; ++v) {
        const Hist current{0.5 + v, 0.25, 0.125};
        g.views.push_back({View{45.0 * v, 10.0}, make_goal(current, g.interval, g.amount), current});
    }
    g.goal = g.views[0].goal;
    g.current = g.views[0].current;
    g.view = g.views[0].view;
    write_goal_file(g, (dir / "goal.json").string());
    const GoalFile r = read_goal_file((dir / "goal.json").string());
    ASSERT_EQ(r.views.size(), 3u);
    for (int v = 0; v < 3; ++v) {
        EXPECT_EQ(r.views[v].goal, g.views[v].goal);
        EXPECT_EQ(r.views[v].current, g.views[v].current);
        EXPECT_EQ(r.views[v].view.yaw, 45.0 * v);
    }
    EXPECT_EQ(r.goal, g.views[0].goal);
    EXPECT_EQ(r.amount.kind, GoalKind::Curve);
    ASSERT_EQ(r.amount.curve.size(), 2u);
    EXPECT_EQ(r.amount.curve[1].factor, 2.0);
    // A single-view goal file as written before multi-view goals: one view, from the top-level fields.
    test::write_file(dir / "old.json", R"({"kind": "vishist-goal", "goal": [0.2, 1], "current": [0.1, 1],
        "interval": [0, 0.4], "scale": 2, "view": {"yaw": 7, "pitch": 3},
        "views": [{"yaw": 7, "pitch": 3, "visibility": [0.2, 1]}]})");
    const GoalFile old = read_goal_file((dir / "old.json").string());
    ASSERT_EQ(old.views.size(), 1u);
    EXPECT_EQ(old.views[0].goal, (Hist{0.2, 1}));
    EXPECT_EQ(old.views[0].view.yaw, 7.0);
    // A view with another bin count is refused, naming the file.
    test::write_file(dir / "bad.json", R"({"kind": "vishist-goal", "goal": [0.2, 1], "interval": [0, 0.4], "scale": 2,
        "views": [{"visibility": [0.2, 1]}, {"visibility": [0.2, 1, 3]}]})");
    try {
        read_goal_file((dir / "bad.json").string());
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("view 1"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace vh

// Goal histograms (docs/semantics.md, Goals): which bins an interval meets, scale/add, increases, the goal file, bad input.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "search/goal.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TEST(GoalTest, IntervalBinsMeetTheClosedInterval) {
    // Bins of 4: [0,.25) [.25,.5) [.5,.75) [.75,1].
    EXPECT_EQ(interval_bins(4, {0.25, 0.5}), (std::vector<int>{1, 2}));  // 0.5 is the first value of bin 2
    EXPECT_EQ(interval_bins(4, {0.3, 0.3}), (std::vector<int>{1}));
    EXPECT_EQ(interval_bins(4, {0.0, 0.25}), (std::vector<int>{0, 1}));
    EXPECT_EQ(interval_bins(4, {0.0, 0.2499}), (std::vector<int>{0}));
    EXPECT_EQ(interval_bins(4, {1.0, 1.0}), (std::vector<int>{3}));  // x = 1 lies in the last bin
    EXPECT_EQ(interval_bins(4, {0.0, 1.0}), (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(interval_bins(32, {0.5, 0.6}).front(), 16);
    EXPECT_EQ(interval_bins(32, {0.5, 0.6}).back(), 19);  // 0.6 * 32 = 19.2
}

TEST(GoalTest, ScaleAndAddChangeOnlyTheIntervalBins) {
    const std::vector<double> m{0.1, 0.2, 0.3, 0.4};
    EXPECT_EQ(make_goal(m, {0.25, 0.5}, {GoalKind::Scale, 2.0}), (std::vector<double>{0.1, 0.4, 0.6, 0.4}));
    EXPECT_EQ(make_goal(m, {0.8, 1.0}, {GoalKind::Scale, 0.0}), (std::vector<double>{0.1, 0.2, 0.3, 0.0}));
    const std::vector<double> added = make_goal(m, {0.0, 0.3}, {GoalKind::Add, -0.15});
    EXPECT_DOUBLE_EQ(added[0], 0.0);  // max(0, 0.1 - 0.15)
    EXPECT_DOUBLE_EQ(added[1], 0.05);
    EXPECT_DOUBLE_EQ(added[2], 0.3);
    EXPECT_DOUBLE_EQ(interval_mass(m, {0.25, 0.5}), 0.5);
    EXPECT_DOUBLE_EQ(*interval_increase(make_goal(m, {0.25, 0.5}, {GoalKind::Scale, 3.0}), m, {0.25, 0.5}), 3.0);
    EXPECT_FALSE(interval_increase(m, {0.0, 0.0, 0.0, 0.0}, {0.0, 1.0}).has_value());
}

TEST(GoalTest, BadIntervalsAndAmountsAreRejected) {
    const std::vector<double> m{0.1, 0.2};
    EXPECT_THROW(make_goal(m, {0.6, 0.4}, {GoalKind::Scale, 2.0}), UsageError);
    EXPECT_THROW(make_goal(m, {-0.1, 0.4}, {GoalKind::Scale, 2.0}), UsageError);
    EXPECT_THROW(make_goal(m, {0.1, 1.5}, {GoalKind::Scale, 2.0}), UsageError);
    EXPECT_THROW(make_goal(m, {0.1, NAN}, {GoalKind::Scale, 2.0}), UsageError);
    EXPECT_THROW(make_goal(m, {0.1, 0.4}, {GoalKind::Scale, -1.0}), UsageError);
    EXPECT_THROW(make_goal(m, {0.1, 0.4}, {GoalKind::Add, INFINITY}), UsageError);
    EXPECT_THROW(make_goal({0.1, -0.2}, {0.1, 0.4}, {GoalKind::Scale, 2.0}), UsageError);
    try {
        make_goal(m, {0.6, 0.4}, {GoalKind::Scale, 2.0});
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("--interval"), std::string::npos) << e.what();
    }
}

TEST(GoalTest, GoalFileRoundTripsAndRejectsOtherFiles) {
    const auto dir = test::temp_dir("goal");
    GoalFile g;
    g.current = {0.5, 0.25, 0.125};
    g.interval = {0.4, 0.7};
    g.amount = {GoalKind::Add, 0.1};
    g.goal = make_goal(g.current, g.interval, g.amount);
    g.view = {30.0, -10.0};
    g.source = "h.json";
    write_goal_file(g, (dir / "goal.json").string());
    const GoalFile r = read_goal_file((dir / "goal.json").string());
    EXPECT_EQ(r.goal, g.goal);
    EXPECT_EQ(r.current, g.current);
    EXPECT_EQ(r.interval.x0, 0.4);
    EXPECT_EQ(r.interval.x1, 0.7);
    EXPECT_EQ(r.amount.kind, GoalKind::Add);
    EXPECT_EQ(r.amount.value, 0.1);
    EXPECT_EQ(r.view.yaw, 30.0);
    EXPECT_EQ(r.view.pitch, -10.0);

    test::write_file(dir / "hist.json", R"({"views": [{"visibility": [0.1, 0.2]}]})");
    EXPECT_THROW(read_goal_file((dir / "hist.json").string()), InputError);
    test::write_file(dir / "neg.json", R"({"kind": "vishist-goal", "goal": [0.1, -1], "interval": [0, 1], "scale": 2})");
    EXPECT_THROW(read_goal_file((dir / "neg.json").string()), InputError);
    test::write_file(dir / "iv.json", R"({"kind": "vishist-goal", "goal": [0.1, 1], "interval": [0.9, 0.1], "scale": 2})");
    EXPECT_THROW(read_goal_file((dir / "iv.json").string()), InputError);
    test::write_file(dir / "noamount.json", R"({"kind": "vishist-goal", "goal": [0.1, 1], "interval": [0.1, 0.9]})");
    EXPECT_THROW(read_goal_file((dir / "noamount.json").string()), InputError);
    EXPECT_THROW(read_goal_file((dir / "missing.json").string()), InputError);
}

}  // namespace
}  // namespace vh

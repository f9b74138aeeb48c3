// Goal histograms (docs/semantics.md, Goals): the bins an interval meets, scaling or adding inside them, and the goal file.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/histogram_run.hpp"
#include "core/histogram_types.hpp"
#include "core/interval.hpp"

namespace vh {

enum class GoalKind { Scale, Add, Curve };
// A control point (x, factor) of a curve goal: x in [0, 1], factor >= 0.
struct CurvePoint {
    double x = 0.0, factor = 1.0;
};
struct GoalAmount {
    GoalKind kind = GoalKind::Scale;
    double value = 1.0;              // F (>= 0) or D (any finite); unused by Curve
    std::vector<CurvePoint> curve;   // Curve: x ascending (docs/formats.md)
};
void validate(const GoalAmount& amount);

// The curve's factor at x: linear between control points, the end values beyond them.
double curve_factor(const std::vector<CurvePoint>& curve, double x);
// Reads a curve file: JSON [[x, factor], ...] (or {"points": [...]}) or CSV lines "x,factor" (a header line and
// '#' comments are skipped). Throws InputError naming the file and the problem.
std::vector<CurvePoint> read_curve_file(const std::string& path);
// The interval a curve goal reports its increase on: the hull of the bins (of `bins`) whose factor is not 1
// ([0, 1] when there is none).
Interval curve_interval(const std::vector<CurvePoint>& curve, int bins);

// goal_b = F M_b (or max(0, M_b + D)) on the bins meeting the interval, M_b elsewhere. Curve:
// goal_b = factor((b + 1/2) / B) M_b on every bin (the interval only names where the increase is measured).
std::vector<double> make_goal(const std::vector<double>& current, const Interval& interval, const GoalAmount& amount);

// Increase of `h` over `start` inside the interval: interval_mass(h) / interval_mass(start);
// nullopt when the start has no visibility there (the ratio is undefined).
std::optional<double> interval_increase(const std::vector<double>& h, const std::vector<double>& start,
                                        const Interval& interval);

// One view of a goal: the goal histogram and the M it was made from.
struct GoalView {
    View view;
    std::vector<double> goal, current;
};

// What `vishist goal` writes (docs/formats.md). The file also holds a "views" list with each view's goal as its
// "visibility", so that histogram readers (plot, distance) take a goal file as a histogram file. A multi-view goal
// (V > 1 views, the same interval and amount in each) lists every view there; goal/current/view then mirror view 0.
struct GoalFile {
    std::vector<double> goal;
    std::vector<double> current;  // the M it was made from
    Interval interval;
    GoalAmount amount;
    View view;
    std::string source;  // the histogram file
    nlohmann::json settings = nlohmann::json::object();  // the source's settings, for reference
    std::vector<GoalView> views;  // every view (views[0] = goal/current/view); read_goal_file always fills it
};
// The goal file of `vishist goal` for views `picked` of `run` (each view's goal made from its M), the run's
// settings recorded, `source` naming the histogram file.
GoalFile make_goal_file(const HistogramRun& run, const std::vector<std::size_t>& picked, const Interval& interval,
                        const GoalAmount& amount, const std::string& source);
nlohmann::json to_json(const GoalFile& goal);
void write_goal_file(const GoalFile& goal, const std::string& path);
// Throws InputError naming the file for a file that is not a goal file or holds bad numbers.
GoalFile read_goal_file(const std::string& path);

}  // namespace vh

// Goal histograms of SPEC §6: the bins an interval meets, scaling or adding inside them, and the goal file.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/histogram_types.hpp"

namespace vh {

// A closed interval [x0, x1] of normalised values, 0 <= x0 <= x1 <= 1.
struct Interval {
    double x0 = 0.0;
    double x1 = 1.0;
};
// Throws UsageError("--interval: ...") unless 0 <= x0 <= x1 <= 1 and both are finite.
void validate(const Interval& interval);

// Whether cell i of n equal cells of [0,1], the half-open range [i/n, (i+1)/n), meets the closed [x0, x1]:
// i/n <= x1 and (i+1)/n > x0. The last cell also holds x = 1 (values are clamped into it), so x0 = 1 meets it.
bool cell_meets(int i, int n, const Interval& interval);
// The bins b of B that meet the interval (never empty for a valid interval).
std::vector<int> interval_bins(int bins, const Interval& interval);
// Sum of h over the bins that meet the interval.
double interval_mass(const std::vector<double>& h, const Interval& interval);

enum class GoalKind { Scale, Add };
struct GoalAmount {
    GoalKind kind = GoalKind::Scale;
    double value = 1.0;  // F (>= 0) or D (any finite)
};
void validate(const GoalAmount& amount);

// goal_b = F M_b (or max(0, M_b + D)) on the bins meeting the interval, M_b elsewhere.
std::vector<double> make_goal(const std::vector<double>& current, const Interval& interval, const GoalAmount& amount);

// Increase of `h` over `start` inside the interval: interval_mass(h) / interval_mass(start);
// nullopt when the start has no visibility there (the ratio is undefined).
std::optional<double> interval_increase(const std::vector<double>& h, const std::vector<double>& start,
                                        const Interval& interval);

// What `vishist goal` writes. The file also holds a "views" list with the goal as its one view's "visibility",
// so that histogram readers (plot, distance) take a goal file as a histogram file.
struct GoalFile {
    std::vector<double> goal;
    std::vector<double> current;  // the M it was made from
    Interval interval;
    GoalAmount amount;
    View view;
    std::string source;  // the histogram file
    nlohmann::json settings = nlohmann::json::object();  // the source's settings, for reference
};
nlohmann::json to_json(const GoalFile& goal);
void write_goal_file(const GoalFile& goal, const std::string& path);
// Throws InputError naming the file for a file that is not a goal file or holds bad numbers.
GoalFile read_goal_file(const std::string& path);

}  // namespace vh

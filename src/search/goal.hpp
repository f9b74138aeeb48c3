// Goal histograms (docs/semantics.md, Goals): the bins an interval meets, scaling or adding inside them, and the goal file.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/histogram_types.hpp"
#include "core/interval.hpp"

namespace vh {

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

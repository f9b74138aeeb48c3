// Goals over several views: the aggregate (mean or max) of the per-view distances, on concatenated histograms.
#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "analysis/distance.hpp"
#include "search/goal.hpp"

namespace vh {

enum class Aggregate { Mean, Max };
Aggregate parse_aggregate(const std::string& text);  // "mean" | "max"; throws UsageError
std::string to_string(Aggregate aggregate);

// A multi-view histogram is its V views' histograms of B bins concatenated (view v = bins [vB, (v+1)B)).
// The distance to a goal concatenated the same way: aggregate over v of distance(h_v, goal_v, metric). The mean is
// summed in view order (deterministic). per_view, when given, receives the V distances. V = 1: distance(h, goal).
double multi_view_distance(std::span<const double> histogram, std::span<const double> goal, std::size_t views,
                           const DistanceOptions& metric, Aggregate aggregate,
                           std::vector<double>* per_view = nullptr);

// The increase over the start pooled over the views: sum_v interval_mass(h_v) / sum_v interval_mass(start_v);
// nullopt when the start has no visibility in the interval in any view.
std::optional<double> multi_view_increase(std::span<const double> histogram, std::span<const double> start,
                                          std::size_t views, const Interval& interval);

}  // namespace vh

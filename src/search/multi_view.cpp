// Aggregates of per-view distances and increases for goals over several views.
#include "search/multi_view.hpp"

#include <algorithm>
#include <limits>

#include "common/error.hpp"

namespace vh {

Aggregate parse_aggregate(const std::string& text) {
    if (text == "mean") return Aggregate::Mean;
    if (text == "max") return Aggregate::Max;
    throw UsageError("--aggregate must be mean or max (got \"" + text + "\")");
}

std::string to_string(Aggregate aggregate) { return aggregate == Aggregate::Mean ? "mean" : "max"; }

namespace {
void check_split(std::size_t size, std::size_t other, std::size_t views) {
    if (views == 0 || size % views != 0 || size != other)
        throw UsageError("a multi-view histogram of " + std::to_string(size) + " values does not split into " +
                         std::to_string(views) + " views like its goal (" + std::to_string(other) + " values)");
}
}  // namespace

double multi_view_distance(std::span<const double> h, std::span<const double> goal, std::size_t views,
                           const DistanceOptions& metric, Aggregate aggregate, std::vector<double>* per_view) {
    check_split(h.size(), goal.size(), views);
    const std::size_t bins = h.size() / views;
    if (per_view) per_view->clear();
    double sum = 0.0, worst = -std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < views; ++v) {
        const double d = distance(h.subspan(v * bins, bins), goal.subspan(v * bins, bins), metric);
        if (per_view) per_view->push_back(d);
        sum += d;
        worst = std::max(worst, d);
    }
    if (views == 1) return sum;
    return aggregate == Aggregate::Mean ? sum / static_cast<double>(views) : worst;
}

std::optional<double> multi_view_increase(std::span<const double> h, std::span<const double> start, std::size_t views,
                                          const Interval& interval) {
    check_split(h.size(), start.size(), views);
    const std::size_t bins = h.size() / views;
    const std::vector<int> in = interval_bins(static_cast<int>(bins), interval);
    double num = 0.0, den = 0.0;
    for (std::size_t v = 0; v < views; ++v)
        for (int b : in) {
            num += h[v * bins + static_cast<std::size_t>(b)];
            den += start[v * bins + static_cast<std::size_t>(b)];
        }
    if (!(den > 0.0)) return std::nullopt;
    return num / den;
}

}  // namespace vh

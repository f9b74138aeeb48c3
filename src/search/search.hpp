// One TF search run (docs/semantics.md, TF search) on the engine: start histogram, goal, GA or depth heuristic, result histogram.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "render/histogram_engine.hpp"
#include "search/depth_heuristic.hpp"
#include "search/genetic.hpp"
#include "search/goal.hpp"
#include "search/search_report.hpp"

namespace vh {

enum class SearchMethod { Genetic, Heuristic };
SearchMethod parse_search_method(const std::string& text);  // "ga" | "heuristic"; throws UsageError
std::string to_string(SearchMethod method);

struct SearchRequest {
    SearchMethod method = SearchMethod::Genetic;
    TfTable start;                             // one row
    std::optional<std::vector<double>> goal;   // a given goal; else make_goal(start histogram, interval, amount)
    GoalAmount amount;
    Interval interval;
    View view;
    HistogramSettings settings;
    GaOptions ga;                              // ga.metric is the distance of both methods
    std::optional<double> heuristic_factor;    // default: chosen to reach the increase asked
    // Called after each batch of histogram evaluations with (evaluations so far, evaluations expected in all).
    std::function<void(std::uint64_t, std::uint64_t)> progress;
};

// Heuristic factors tried when --factor is not given: 2^(j/2) for j in [low, high], then bisection steps.
inline constexpr int kHeuristicGridLow = -24, kHeuristicGridHigh = 8, kHeuristicBisections = 8;

struct HeuristicCandidate {
    double factor = 1.0;
    double distance = 0.0;
    std::optional<double> increase;
};

struct SearchOutcome {
    TfTable result;
    std::vector<double> start_histogram, goal, result_histogram;
    double start_distance = 0.0, result_distance = 0.0;
    std::optional<double> increase_asked, increase_reached;
    std::uint64_t evaluations = 0;  // histogram evaluations, the start's included
    double wall_seconds = 0.0;
    std::vector<GaGeneration> generations;  // GA only
    std::optional<GaResult> ga;
    std::optional<HeuristicResult> heuristic;
    std::vector<std::uint64_t> slice_counts;  // heuristic only
    std::vector<HeuristicCandidate> heuristic_candidates;
};

SearchOutcome run_search(HistogramEngine& engine, const SearchRequest& request);

// The report of a run: method, seed, settings, histograms, distances, increases, evaluations, time, generations,
// plus method details (GA options and best-ever member, or heuristic factor and slice weights).
SearchReport make_report(const SearchRequest& request, const SearchOutcome& outcome, const HistogramEngine& engine);

}  // namespace vh

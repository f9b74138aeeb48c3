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
#include "search/gradient_search.hpp"
#include "search/multi_view.hpp"
#include "search/search_report.hpp"

namespace vh {

enum class SearchMethod { Genetic, Heuristic, Gradient };
SearchMethod parse_search_method(const std::string& text);  // "ga" | "heuristic" | "gradient"; throws UsageError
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
    GradientOptions gradient;                  // --method gradient
    // The start's control points in normalised space (the gradient method's knots start from them); without them
    // the table's entry centres stand in.
    std::optional<TransferFunction> start_points;
    // A goal over several views (search/multi_view.hpp): with 2 or more views here, `view` and `goal` are unused,
    // every method minimises the aggregate of the per-view distances, all views evaluated in one launch.
    std::vector<View> views;
    std::vector<std::vector<double>> view_goals;  // given goals of those views (else made from their starts)
    Aggregate aggregate = Aggregate::Mean;
    // Called after each batch of histogram evaluations with (evaluations so far, evaluations expected in all).
    std::function<void(std::uint64_t, std::uint64_t)> progress;
    // Evaluates a batch of TFs at `views` (result[t][v], as HistogramEngine::compute_many_views) in place of the
    // engine's compute_many / compute_many_views, for the GA's generations and the heuristic's factor grid; the
    // same bits and evaluation count (src/dist splits the batch across MPI ranks).
    std::function<std::vector<std::vector<ViewHistogram>>(const std::vector<TfTable>&, const std::vector<View>&)>
        evaluate_batch;
};

// Heuristic factors tried when --factor is not given: 2^(j/2) for j in [low, high], then bisection steps.
inline constexpr int kHeuristicGridLow = -24, kHeuristicGridHigh = 8, kHeuristicBisections = 8;

struct HeuristicCandidate {
    double factor = 1.0;
    double distance = 0.0;
    std::optional<double> increase;
};

// The heuristic's choice of factor, shared by the single- and multi-view searches (docs/search.md): the grid
// 2^(j/2) (or the one fixed factor), the gap |log(reached / asked)| of an increase, and the better of two candidates
// (smaller gap, then higher fitness).
std::vector<double> heuristic_factors(std::optional<double> fixed_factor);
double increase_gap(const std::optional<double>& increase, double asked);
bool better_candidate(const HeuristicCandidate& candidate, const HeuristicCandidate& best, double asked);
// The factor search itself: `evaluate(factors)` evaluates those factors' TFs and appends one candidate each to
// `scored` (which starts empty). The factors are evaluated in one call and the best kept (better_candidate); then,
// unless the factor is fixed, the bracket between the best and its neighbour across the asked increase is bisected
// in log factor kHeuristicBisections times, one factor per call, a bisected one kept when its gap is smaller.
// Returns the index in `scored` of the chosen candidate.
std::size_t choose_heuristic_factor(const std::vector<double>& factors, bool fixed_factor, double asked,
                                    const std::vector<HeuristicCandidate>& scored,
                                    const std::function<void(const std::vector<double>&)>& evaluate);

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
    std::optional<GradientSearchResult> gradient;  // gradient only: the control-point TF and the run's trace
    // Multi-view runs: each view's histograms and distances (start_histogram, goal and result_histogram are then
    // view 0's; start_distance and result_distance the aggregates; increases pooled over the views).
    std::vector<View> views;
    std::vector<std::vector<double>> view_start, view_goal, view_result;
    std::vector<double> view_start_distance, view_result_distance;
};

// Throws UsageError for settings, interval, start TF (one row) or GA options a search cannot use.
void validate(const SearchRequest& request);
SearchOutcome run_search(HistogramEngine& engine, const SearchRequest& request);
// The multi-view search (run_search calls it when request.views has 2 or more views): search_multi_view.cpp.
SearchOutcome run_search_multi_view(HistogramEngine& engine, const SearchRequest& request);

// The report of a run: method, seed, settings, histograms, distances, increases, evaluations, time, generations,
// plus method details (GA options and best-ever member, or heuristic factor and slice weights).
SearchReport make_report(const SearchRequest& request, const SearchOutcome& outcome, const HistogramEngine& engine);

}  // namespace vh

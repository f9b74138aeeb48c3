// The TF search for a goal over several views: GA or depth heuristic on the aggregate of the per-view distances.
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "search/gradient_method.hpp"
#include "search/search.hpp"
#include "render/slice_counts.hpp"

namespace vh {

namespace {

// The views' histograms concatenated (view v at [vB, (v+1)B)).
std::vector<double> concatenated(const std::vector<ViewHistogram>& hs) {
    std::vector<double> out;
    for (const ViewHistogram& h : hs) out.insert(out.end(), h.visibility.begin(), h.visibility.end());
    return out;
}

std::vector<std::vector<double>> split(const std::vector<double>& h, std::size_t views) {
    const std::size_t bins = h.size() / views;
    std::vector<std::vector<double>> out;
    for (std::size_t v = 0; v < views; ++v)
        out.emplace_back(h.begin() + static_cast<std::ptrdiff_t>(v * bins),
                         h.begin() + static_cast<std::ptrdiff_t>((v + 1) * bins));
    return out;
}

}  // namespace

SearchOutcome run_search_multi_view(HistogramEngine& engine, const SearchRequest& q) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t evaluations0 = engine.evaluations();
    validate(q);
    const std::vector<View>& views = q.views;
    const std::size_t nv = views.size();
    if (nv == 0) throw UsageError("a multi-view search needs at least one view");
    if (!q.view_goals.empty() && q.view_goals.size() != nv)
        throw UsageError("the goal has " + std::to_string(q.view_goals.size()) + " views but " + std::to_string(nv) +
                         " views are searched");
    SearchOutcome out;
    out.views = views;
    const std::vector<double> start = concatenated(engine.compute(q.start, q.settings, views));
    const std::size_t bins = start.size() / nv;
    std::vector<double> goal;
    for (std::size_t v = 0; v < nv; ++v) {
        const std::vector<double> sv(start.begin() + static_cast<std::ptrdiff_t>(v * bins),
                                     start.begin() + static_cast<std::ptrdiff_t>((v + 1) * bins));
        if (!q.view_goals.empty()) {
            const std::vector<double>& g = q.view_goals[v];
            if (g.size() != bins)
                throw UsageError("the goal's view " + std::to_string(v) + " has " + std::to_string(g.size()) +
                                 " bins but --bins is " + std::to_string(bins));
            validate_histogram(g, "goal view " + std::to_string(v));
            goal.insert(goal.end(), g.begin(), g.end());
        } else {
            const std::vector<double> g = make_goal(sv, q.interval, q.amount);
            goal.insert(goal.end(), g.begin(), g.end());
        }
    }
    auto score = [&](const std::vector<double>& h) {
        return multi_view_distance(h, goal, nv, q.ga.metric, q.aggregate);
    };
    out.start_distance = score(start);
    out.increase_asked = multi_view_increase(goal, start, nv, q.interval);
    std::vector<double> result;

    if (q.method == SearchMethod::Genetic) {
        const std::uint64_t expected = nv * (1 + static_cast<std::uint64_t>(q.ga.population) * q.ga.generations);
        std::uint64_t done = nv;
        EvaluateFn evaluate = [&](const std::vector<TfTable>& tables) {
            const auto hs = q.evaluate_batch ? q.evaluate_batch(tables, views)
                                            : engine.compute_many_views(tables, q.settings, views);
            done += hs.size() * nv;
            if (q.progress) q.progress(done, expected);
            std::vector<std::vector<double>> ms;
            ms.reserve(hs.size());
            for (const auto& per_view : hs) ms.push_back(concatenated(per_view));
            return ms;
        };
        GaResult ga = run_genetic(q.start, goal, q.interval, out.increase_asked.value_or(1.0), q.ga, evaluate, score);
        out.result = ga.result.table;
        result = ga.result.histogram;
        out.result_distance = ga.result.distance;
        out.generations = ga.generations;
        out.ga = std::move(ga);
    } else if (q.method == SearchMethod::Gradient) {
        out.gradient = run_gradient_method(engine, q, views, split(goal, nv), out.increase_asked.value_or(1.0));
        out.result = out.gradient->table;
        for (const auto& h : out.gradient->histograms) result.insert(result.end(), h.begin(), h.end());
        out.result_distance = score(result);
    } else {
        // The depth heuristic on the slice counts pooled over the views (slice k = the k-th sample along each
        // view's rays; views with fewer slices add nothing to the deeper ones), the factor chosen as in run_search:
        // the candidate whose pooled increase is nearest the asked one, ties by the aggregate distance.
        for (const View& v : views) {
            const std::vector<std::uint64_t> n =
                slice_counts(engine, q.settings, v, q.interval, engine.config().double_accumulation);
            if (n.size() > out.slice_counts.size()) out.slice_counts.resize(n.size(), 0);
            for (std::size_t k = 0; k < n.size(); ++k) out.slice_counts[k] += n[k];
        }
        const double asked = out.increase_asked.value_or(1.0);
        const bool more = !(asked < 1.0);
        const std::vector<double> factors = heuristic_factors(q.heuristic_factor);
        const std::uint64_t expected = nv * (1 + factors.size() + (q.heuristic_factor ? 0 : kHeuristicBisections));
        std::vector<HeuristicResult> candidates;
        std::vector<std::vector<double>> hs;
        auto evaluate = [&](const std::vector<double>& fs) {
            for (double f : fs) {
                candidates.push_back(depth_heuristic(q.start, q.interval, f, out.slice_counts, more));
                hs.push_back(concatenated(engine.compute(candidates.back().table, q.settings, views)));  // one launch
                if (q.progress) q.progress(nv * (1 + hs.size()), expected);
                const std::vector<double>& h = hs.back();
                out.heuristic_candidates.push_back({f, score(h), multi_view_increase(h, start, nv, q.interval)});
            }
        };
        const std::size_t best =
            choose_heuristic_factor(factors, q.heuristic_factor.has_value(), asked, out.heuristic_candidates, evaluate);
        HeuristicResult h = std::move(candidates[best]);
        out.result = h.table;
        result = hs[best];
        out.result_distance = out.heuristic_candidates[best].distance;
        out.heuristic = std::move(h);
    }
    out.increase_reached = multi_view_increase(result, start, nv, q.interval);
    multi_view_distance(start, goal, nv, q.ga.metric, q.aggregate, &out.view_start_distance);
    multi_view_distance(result, goal, nv, q.ga.metric, q.aggregate, &out.view_result_distance);
    out.view_start = split(start, nv);
    out.view_goal = split(goal, nv);
    out.view_result = split(result, nv);
    out.start_histogram = out.view_start.front();
    out.goal = out.view_goal.front();
    out.result_histogram = out.view_result.front();
    out.evaluations = engine.evaluations() - evaluations0 + (out.gradient ? nv * out.gradient->evaluations : 0);
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace vh

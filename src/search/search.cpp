// Runs the GA or the depth heuristic on the engine and gathers what the report needs.
#include "search/search.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "render/view_geometry.hpp"
#include "render/slice_counts.hpp"
#include "search/gradient_method.hpp"

namespace vh {

namespace {
// compute_many(tables, settings, view), through the request's evaluate_batch when it has one.
std::vector<ViewHistogram> evaluate_tables(HistogramEngine& engine, const SearchRequest& q,
                                           const std::vector<TfTable>& tables) {
    if (!q.evaluate_batch) return engine.compute_many(tables, q.settings, q.view);
    std::vector<ViewHistogram> out;
    for (std::vector<ViewHistogram>& per_tf : q.evaluate_batch(tables, {q.view})) out.push_back(std::move(per_tf.at(0)));
    return out;
}
}  // namespace

std::vector<double> heuristic_factors(std::optional<double> fixed_factor) {
    if (fixed_factor) return {*fixed_factor};
    std::vector<double> factors;
    for (int j = kHeuristicGridLow; j <= kHeuristicGridHigh; ++j) factors.push_back(std::exp2(j / 2.0));
    return factors;
}

double increase_gap(const std::optional<double>& increase, double asked) {
    if (!increase) return std::numeric_limits<double>::infinity();
    if (asked > 0.0 && *increase > 0.0) return std::abs(std::log(*increase / asked));
    return *increase == asked ? 0.0 : std::numeric_limits<double>::infinity();
}

bool better_candidate(const HeuristicCandidate& candidate, const HeuristicCandidate& best, double asked) {
    const double gap = increase_gap(candidate.increase, asked), best_gap = increase_gap(best.increase, asked);
    return gap < best_gap || (gap == best_gap && fitness(candidate.distance) > fitness(best.distance));
}

std::size_t choose_heuristic_factor(const std::vector<double>& factors, bool fixed_factor, double asked,
                                    const std::vector<HeuristicCandidate>& scored,
                                    const std::function<void(const std::vector<double>&)>& evaluate) {
    evaluate(factors);
    std::size_t best = 0;
    for (std::size_t i = 1; i < scored.size(); ++i)
        if (better_candidate(scored[i], scored[best], asked)) best = i;
    if (fixed_factor || factors.size() < 2) return best;
    // Bracket: the neighbour on the other side of the asked increase, if any.
    const double inc_best = scored[best].increase.value_or(asked);
    std::size_t other = best;
    if (inc_best < asked && best + 1 < factors.size()) other = best + 1;
    if (inc_best > asked && best > 0) other = best - 1;
    double lo_f = std::min(factors[best], factors[other]), hi_f = std::max(factors[best], factors[other]);
    for (int step = 0; other != best && step < kHeuristicBisections; ++step) {
        const double mid = std::sqrt(lo_f * hi_f);
        evaluate({mid});
        const HeuristicCandidate& c = scored.back();
        if (increase_gap(c.increase, asked) < increase_gap(scored[best].increase, asked)) best = scored.size() - 1;
        if (c.increase.value_or(asked) < asked) lo_f = mid;
        else hi_f = mid;
    }
    return best;
}

SearchMethod parse_search_method(const std::string& text) {
    if (text == "ga") return SearchMethod::Genetic;
    if (text == "heuristic") return SearchMethod::Heuristic;
    if (text == "gradient") return SearchMethod::Gradient;
    throw UsageError("--method must be ga, heuristic or gradient (got \"" + text + "\")");
}

std::string to_string(SearchMethod method) {
    return method == SearchMethod::Genetic ? "ga" : method == SearchMethod::Heuristic ? "heuristic" : "gradient";
}


void validate(const SearchRequest& q) {
    validate(q.settings);
    validate(q.interval);
    validate(q.start, "start transfer function");
    if (q.start.rows != 1) throw UsageError("the start TF must be one-dimensional (one row)");
    if (q.method == SearchMethod::Genetic) validate(q.ga, q.start.entries);
}

SearchOutcome run_search(HistogramEngine& engine, const SearchRequest& q) {
    if (q.views.size() >= 2) return run_search_multi_view(engine, q);
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t evaluations0 = engine.evaluations();
    validate(q);
    SearchOutcome out;
    out.start_histogram = engine.compute(q.start, q.settings, {q.view}).front().visibility;
    if (q.goal) {
        if (q.goal->size() != out.start_histogram.size())
            throw UsageError("the goal has " + std::to_string(q.goal->size()) + " bins but --bins is " +
                             std::to_string(out.start_histogram.size()));
        validate_histogram(*q.goal, "goal");
        out.goal = *q.goal;
    } else {
        out.goal = make_goal(out.start_histogram, q.interval, q.amount);
    }
    out.start_distance = distance(out.start_histogram, out.goal, q.ga.metric);
    out.increase_asked = interval_increase(out.goal, out.start_histogram, q.interval);

    if (q.method == SearchMethod::Genetic) {
        const std::uint64_t expected = 1 + static_cast<std::uint64_t>(q.ga.population) * q.ga.generations;
        std::uint64_t done = 1;
        EvaluateFn evaluate = [&](const std::vector<TfTable>& tables) {
            std::vector<ViewHistogram> hs = evaluate_tables(engine, q, tables);
            done += hs.size();
            if (q.progress) q.progress(done, expected);
            std::vector<std::vector<double>> ms;
            ms.reserve(hs.size());
            for (ViewHistogram& h : hs) ms.push_back(std::move(h.visibility));
            return ms;
        };
        GaResult ga = run_genetic(q.start, out.goal, q.interval, out.increase_asked.value_or(1.0), q.ga, evaluate);
        out.result = ga.result.table;
        out.result_histogram = ga.result.histogram;
        out.result_distance = ga.result.distance;
        out.generations = ga.generations;
        out.ga = std::move(ga);
    } else if (q.method == SearchMethod::Gradient) {
        out.gradient = run_gradient_method(engine, q, {q.view}, {out.goal}, out.increase_asked.value_or(1.0));
        out.result = out.gradient->table;
        out.result_histogram = out.gradient->histograms.front();
        out.result_distance = distance(out.result_histogram, out.goal, q.ga.metric);
    } else {
        out.slice_counts = slice_counts(engine, q.settings, q.view, q.interval,
                                        engine.config().double_accumulation);
        // The factor: fixed when given; otherwise the grid 2^(j/2), j = -24 .. 8, in one compute_many, then the
        // candidate whose increase is nearest the asked one (|log(reached / asked)|), refined by bisection in log
        // factor between its neighbours (docs/search.md). The distance alone cannot choose: partial-matching EMD is
        // 0 whenever one histogram lies under the other bin by bin, as F * M does over M.
        const double asked = out.increase_asked.value_or(1.0);
        const bool more = !(asked < 1.0);
        const std::vector<double> factors = heuristic_factors(q.heuristic_factor);
        const std::uint64_t expected = 1 + factors.size() + (q.heuristic_factor ? 0 : kHeuristicBisections);
        std::vector<HeuristicResult> candidates;
        std::vector<ViewHistogram> hs;
        auto evaluate = [&](const std::vector<double>& fs) {
            std::vector<TfTable> tables;
            for (double f : fs) {
                candidates.push_back(depth_heuristic(q.start, q.interval, f, out.slice_counts, more));
                tables.push_back(candidates.back().table);
            }
            // The grid in one batch (split across MPI ranks where there are several); a bisection step on its own.
            std::vector<ViewHistogram> batch = hs.empty() ? evaluate_tables(engine, q, tables)
                                                          : engine.compute(tables.front(), q.settings, {q.view});
            for (ViewHistogram& h : batch) {
                out.heuristic_candidates.push_back({candidates[hs.size()].factor,
                                                    distance(h.visibility, out.goal, q.ga.metric),
                                                    interval_increase(h.visibility, out.start_histogram, q.interval)});
                hs.push_back(std::move(h));
            }
            if (q.progress) q.progress(1 + hs.size(), expected);
        };
        const std::size_t best =
            choose_heuristic_factor(factors, q.heuristic_factor.has_value(), asked, out.heuristic_candidates, evaluate);
        HeuristicResult h = std::move(candidates[best]);
        out.result = h.table;
        out.result_histogram = hs[best].visibility;
        out.result_distance = out.heuristic_candidates[best].distance;
        out.heuristic = std::move(h);
    }
    out.increase_reached = interval_increase(out.result_histogram, out.start_histogram, q.interval);
    out.evaluations = engine.evaluations() - evaluations0 + (out.gradient ? out.gradient->evaluations : 0);
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

SearchReport make_report(const SearchRequest& q, const SearchOutcome& o, const HistogramEngine& engine) {
    SearchReport r;
    r.method = to_string(q.method);
    r.seed = q.ga.seed;
    const ViewGeometry g = make_view_geometry(engine.volume(), q.view, q.settings.step, q.settings.ray_spacing);
    const auto [lo, hi] = engine.value_range(q.settings);
    r.settings = {{"bins", q.settings.bins},
                  {"tf_entries", q.settings.tf_entries},
                  {"step", q.settings.step},
                  {"ray_spacing", q.settings.ray_spacing},
                  {"ert", q.settings.ert},
                  {"interpolation", to_string(q.settings.interpolation)},
                  {"range", {lo, hi}},
                  {"image", {g.width, g.height}},
                  {"samples_per_ray", g.samples_per_ray},
                  {"precision", engine.config().double_accumulation ? "double" : "float"}};
    r.metric = metric_name(q.ga.metric);
    r.start = o.start_histogram;
    r.goal = o.goal;
    r.result = o.result_histogram;
    r.start_distance = o.start_distance;
    r.result_distance = o.result_distance;
    r.interval = q.interval;
    r.increase_asked = o.increase_asked;
    r.increase_reached = o.increase_reached;
    r.evaluations = o.evaluations;
    r.wall_seconds = o.wall_seconds;
    r.generations = o.generations;
    auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    r.extra["view"] = {{"yaw", q.view.yaw}, {"pitch", q.view.pitch}};
    r.extra["volume"] = engine.volume().path;
    r.extra["interval_bins"] = interval_bins(q.settings.bins, q.interval);
    if (o.ga) {
        const GaOptions& a = q.ga;
        r.extra["ga"] = {{"population", a.population}, {"excluded", a.excluded}, {"generations", a.generations},
                         {"p_c", a.p_c}, {"p_m", a.p_m}, {"crossover", to_string(a.crossover)},
                         {"random_share", a.random_share}, {"intervals", a.intervals}, {"elite", a.elite}, {"include_start", a.include_start},
                         {"outside_factor", {a.outside_low, a.outside_high}}};
        r.extra["best_ever"] = {{"generation", o.ga->best_ever_generation},
                                {"distance", number(o.ga->best_ever.distance)},
                                {"histogram", o.ga->best_ever.histogram},
                                {"increase_reached", interval_increase(o.ga->best_ever.histogram, o.start_histogram,
                                                                       q.interval).value_or(NAN)}};
        if (!std::isfinite(r.extra["best_ever"]["increase_reached"].get<double>()))
            r.extra["best_ever"]["increase_reached"] = nullptr;
    }
    if (o.gradient) r.extra["gradient"] = gradient_report(q.gradient, *o.gradient);
    if (!o.views.empty()) {
        // A multi-view run: start/goal/result above are view 0's; every view's histograms and distances here.
        nlohmann::json views = nlohmann::json::array();
        for (std::size_t v = 0; v < o.views.size(); ++v)
            views.push_back({{"yaw", o.views[v].yaw}, {"pitch", o.views[v].pitch},
                             {"start_distance", number(o.view_start_distance[v])},
                             {"result_distance", number(o.view_result_distance[v])}, {"start", o.view_start[v]},
                             {"goal", o.view_goal[v]}, {"result", o.view_result[v]}});
        r.extra["views"] = views;
        r.extra["aggregate"] = to_string(q.aggregate);
    }
    if (o.heuristic) {
        nlohmann::json tried = nlohmann::json::array();
        for (const HeuristicCandidate& c : o.heuristic_candidates)
            tried.push_back({{"factor", c.factor}, {"distance", number(c.distance)},
                             {"increase", c.increase ? nlohmann::json(*c.increase) : nlohmann::json(nullptr)}});
        r.extra["heuristic"] = {{"factor", o.heuristic->factor},
                                {"factor_chosen", q.heuristic_factor ? "given" : "candidate whose increase is nearest the asked"},
                                {"candidates", tried},
                                {"slice_counts", o.slice_counts},
                                {"weights", o.heuristic->weights}};
    }
    return r;
}

}  // namespace vh

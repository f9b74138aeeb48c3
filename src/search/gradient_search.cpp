// The gradient TF search: knots, objective (loss + interval mass + roughness) and its gradient, NLopt's L-BFGS.
#include "search/gradient_search.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <nlopt.hpp>

#include "analysis/emd_hat.hpp"
#include "core/error.hpp"

namespace vh {

void validate(const GradientOptions& o) {
    if (o.max_control_points < 2 || o.max_control_points > 256)
        throw UsageError("--control-points must be in 2..256 (got " + std::to_string(o.max_control_points) + ")");
    if (!std::isfinite(o.roughness) || o.roughness < 0.0) throw UsageError("--roughness must be a finite number >= 0");
    if (!std::isfinite(o.mass_weight) || o.mass_weight < 0.0)
        throw UsageError("--mass-weight must be a finite number >= 0");
    if (o.max_evaluations < 1 + kGradientCallCost)
        throw UsageError("--max-evaluations must be at least " + std::to_string(1 + kGradientCallCost) + " (got " +
                         std::to_string(o.max_evaluations) + ")");
    if (o.algorithm != "lbfgs" && o.algorithm != "mma" && o.algorithm != "slsqp")
        throw UsageError("--algorithm must be lbfgs, mma or slsqp (got \"" + o.algorithm + "\")");
}

std::vector<double> control_positions(const std::vector<double>& start_x, const Interval& interval, int bins,
                                      int entries, int max_points) {
    const double merge = 0.5 / entries;
    const std::vector<int> ib = interval_bins(bins, interval);
    const double lo_edge = static_cast<double>(ib.front()) / bins, hi_edge = static_cast<double>(ib.back() + 1) / bins;
    // The TF is sampled at entry centres (e + 1/2) / entries: a knot on the centre of the last entry below the
    // interval's bins and one on the first above them, beside the knots on the edges, let the opacity step at the
    // bin edge instead of ramping across the neighbour bin (which then overshot its goal: cthead x2 L1 0.031 ->
    // 0.019, engine x2 0.022 -> 0.003, docs/search.md).
    std::vector<double> required{0.0, 1.0, interval.x0, interval.x1, lo_edge, hi_edge, lo_edge - 1.0 / bins,
                                 hi_edge + 1.0 / bins, lo_edge - 0.5 / entries, hi_edge + 0.5 / entries};
    auto add_unique = [&](std::vector<double>& xs, double x) {
        x = std::clamp(x, 0.0, 1.0);
        for (double y : xs)
            if (std::abs(y - x) < merge) return false;
        xs.push_back(x);
        return true;
    };
    std::vector<double> knots;
    for (double x : required) add_unique(knots, x);
    std::sort(knots.begin(), knots.end());
    while (static_cast<int>(knots.size()) > max_points) knots.erase(knots.begin() + knots.size() / 2);  // tiny K only
    // The start's own points, evenly thinned to the room left.
    std::vector<double> extra;
    for (double x : start_x) {
        std::vector<double> all = knots;
        all.insert(all.end(), extra.begin(), extra.end());
        if (add_unique(all, x)) extra.push_back(std::clamp(x, 0.0, 1.0));
    }
    std::sort(extra.begin(), extra.end());
    const std::size_t room = static_cast<std::size_t>(max_points) - knots.size();
    if (extra.size() > room) {
        std::vector<double> kept;
        for (std::size_t i = 0; i < room; ++i) kept.push_back(extra[(2 * i + 1) * extra.size() / (2 * room)]);
        extra = kept;
    }
    knots.insert(knots.end(), extra.begin(), extra.end());
    std::sort(knots.begin(), knots.end());
    // Fill: the midpoint of the widest gap (the leftmost of equal gaps), while the gap can take a knot.
    while (static_cast<int>(knots.size()) < max_points) {
        std::size_t widest = 0;
        for (std::size_t i = 1; i + 1 < knots.size(); ++i)
            if (knots[i + 1] - knots[i] > knots[widest + 1] - knots[widest]) widest = i;
        if (knots[widest + 1] - knots[widest] < 2.0 * merge) break;
        knots.insert(knots.begin() + widest + 1, 0.5 * (knots[widest] + knots[widest + 1]));
    }
    return knots;
}

namespace {

// Entry e of the table is weight[e] * p[knot[e]] + (1 - weight[e]) * ... as sample_table interpolates.
struct KnotWeights {
    std::vector<int> left;        // knot below entry e (or the end knot)
    std::vector<double> weight;   // weight of knot left+1 (0 when the entry is outside or on the end)
};

KnotWeights interpolation_of(const std::vector<double>& knots, int entries) {
    KnotWeights m;
    m.left.resize(entries);
    m.weight.resize(entries);
    for (int e = 0; e < entries; ++e) {
        const double x = (e + 0.5) / entries;
        if (x <= knots.front()) {
            m.left[e] = 0;
            m.weight[e] = 0.0;
        } else if (x >= knots.back()) {
            m.left[e] = static_cast<int>(knots.size()) - 1;
            m.weight[e] = 0.0;
        } else {
            const int upper = static_cast<int>(std::upper_bound(knots.begin(), knots.end(), x) - knots.begin());
            m.left[e] = upper - 1;
            m.weight[e] = (x - knots[upper - 1]) / (knots[upper] - knots[upper - 1]);
        }
    }
    return m;
}

TransferFunction knots_tf(const std::vector<double>& knots, const std::vector<double>& p,
                          const TransferFunction& colors) {
    TransferFunction tf;
    for (std::size_t j = 0; j < knots.size(); ++j) tf.opacity.push_back({knots[j], std::clamp(p[j], 0.0, 1.0)});
    tf.color = colors.color;
    tf.source = "vishist optimize --method gradient";
    return tf;
}

double interpolate_start(const TransferFunction& start, double x) {
    const auto& pts = start.opacity;
    if (x <= pts.front().x) return pts.front().alpha;
    if (x >= pts.back().x) return pts.back().alpha;
    const auto upper = std::upper_bound(pts.begin(), pts.end(), x, [](double v, const OpacityPoint& q) { return v < q.x; });
    const OpacityPoint &p1 = *upper, &p0 = *(upper - 1);
    if (p1.x == p0.x) return p1.alpha;
    const double w = (x - p0.x) / (p1.x - p0.x);
    return (1 - w) * p0.alpha + w * p1.alpha;
}

// lambda * sum_j (h (s_j - s_{j-1}))^2 and its gradient (added into grad).
double roughness(const std::vector<double>& x, const std::vector<double>& p, double lambda, std::vector<double>& grad) {
    const std::size_t k = x.size();
    if (k < 3 || lambda == 0.0) return 0.0;
    const double h = 1.0 / static_cast<double>(k - 1);
    std::vector<double> slope(k - 1);
    for (std::size_t j = 0; j + 1 < k; ++j) slope[j] = (p[j + 1] - p[j]) / (x[j + 1] - x[j]);
    double value = 0.0;
    std::vector<double> d_slope(k - 1, 0.0);
    for (std::size_t j = 1; j + 1 < k; ++j) {
        const double d = h * (slope[j] - slope[j - 1]);
        value += lambda * d * d;
        d_slope[j] += 2.0 * lambda * d * h;
        d_slope[j - 1] -= 2.0 * lambda * d * h;
    }
    for (std::size_t j = 0; j + 1 < k; ++j) {
        const double g = d_slope[j] / (x[j + 1] - x[j]);
        grad[j + 1] += g;
        grad[j] -= g;
    }
    return value;
}

LossGradient view_loss(const GradientSearchInput& in, const std::vector<double>& m, const std::vector<double>& goal) {
    if (in.loss == GradientLossKind::L2) return l2_loss(m, goal);
    if (in.loss == GradientLossKind::EmdHat) {
        EmdHatResult r = emd_hat_detailed(m, goal, in.emd_hat);
        return {r.value, std::move(r.grad_a)};
    }
    return smooth_l1_loss(m, goal);
}

nlopt::algorithm algorithm_of(const std::string& name) {
    if (name == "mma") return nlopt::LD_MMA;
    if (name == "slsqp") return nlopt::LD_SLSQP;
    return nlopt::LD_LBFGS;
}

std::string result_name(nlopt::result r) {
    switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget reached";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff limited";
    case nlopt::FORCED_STOP: return "forced stop";
    default: return "failure";
    }
}

}  // namespace

GradientSearchResult run_gradient_search(HistogramGradient& gradient, const HistogramSettings& settings,
                                         const GradientSearchInput& in) {
    validate(in.options);
    validate(in.start, "start transfer function");
    if (in.start.data_space) throw Error("run_gradient_search takes a start TF in normalised space");
    if (in.goals.size() != gradient.views()) throw Error("gradient search: one goal per view expected");
    const int entries = settings.tf_entries;
    std::vector<double> start_x;
    for (const OpacityPoint& q : in.start.opacity) start_x.push_back(q.x);
    const std::vector<double> knots =
        control_positions(start_x, in.interval, settings.bins, entries, in.options.max_control_points);
    const std::size_t k = knots.size();
    const KnotWeights interp = interpolation_of(knots, entries);
    std::vector<double> p(k);
    const std::vector<int> ib = interval_bins(settings.bins, in.interval);
    const double lo_edge = static_cast<double>(ib.front()) / settings.bins;
    const double hi_edge = static_cast<double>(ib.back() + 1) / settings.bins;
    const double factor = std::isfinite(in.interval_factor) && in.interval_factor >= 0.0 ? in.interval_factor : 1.0;
    for (std::size_t j = 0; j < k; ++j) {
        p[j] = std::clamp(interpolate_start(in.start, knots[j]), 0.0, 1.0);
        if (knots[j] >= lo_edge && knots[j] <= hi_edge) p[j] = std::min(1.0, p[j] * factor);
    }
    std::vector<double> goal_mass(in.goals.size(), 0.0);
    for (std::size_t v = 0; v < in.goals.size(); ++v)
        for (int b : ib) goal_mass[v] += in.goals[v][b];

    GradientSearchResult out;
    const int max_calls = (in.options.max_evaluations - 1) / kGradientCallCost;
    double loss_scale = 0.0;  // the start's aggregated loss: the objective starts near 1 whatever the units
    double best = std::numeric_limits<double>::infinity();
    std::exception_ptr failure;

    struct Parts {
        double objective, loss, mass, rough;
    };
    // Objective and gradient at knot opacities x; keeps the best point's TF and histograms.
    auto evaluate = [&](const std::vector<double>& x, std::vector<double>& grad) -> Parts {
        const TransferFunction tf = knots_tf(knots, x, in.start);
        const TfTable table = sample_table(tf, entries, 0.0, 1.0);
        const std::vector<ViewHistogram> hs = gradient.evaluate(table);
        const std::size_t views = hs.size();
        std::vector<LossGradient> losses;
        for (std::size_t v = 0; v < views; ++v) losses.push_back(view_loss(in, hs[v].visibility, in.goals[v]));
        if (loss_scale == 0.0) {
            double start = 0.0;
            for (const auto& l : losses)
                start = in.aggregate == Aggregate::Max ? std::max(start, l.value) : start + l.value / views;
            loss_scale = start > 0.0 ? start : 1.0;
        }
        // Aggregate: mean over views, or the largest view (its gradient).
        std::vector<std::vector<double>> d_mean(views, std::vector<double>(settings.bins, 0.0));
        double loss = 0.0;
        if (in.aggregate == Aggregate::Max) {
            std::size_t worst = 0;
            for (std::size_t v = 1; v < views; ++v)
                if (losses[v].value > losses[worst].value) worst = v;
            loss = losses[worst].value / loss_scale;
            for (int b = 0; b < settings.bins; ++b) d_mean[worst][b] = losses[worst].d_mean[b] / loss_scale;
        } else {
            for (std::size_t v = 0; v < views; ++v) {
                loss += losses[v].value / (loss_scale * views);
                for (int b = 0; b < settings.bins; ++b) d_mean[v][b] = losses[v].d_mean[b] / (loss_scale * views);
            }
        }
        // The interval mass pooled over the views against the goal's (the increase asked).
        double mass = 0.0, goal_total = 0.0, total = 0.0;
        for (std::size_t v = 0; v < views; ++v) {
            goal_total += goal_mass[v];
            for (int b : ib) total += hs[v].visibility[b];
        }
        if (goal_total > 0.0) {
            const double r = total / goal_total - 1.0;
            mass = in.options.mass_weight * r * r;
            const double d = 2.0 * in.options.mass_weight * r / goal_total;
            for (std::size_t v = 0; v < views; ++v)
                for (int b : ib) d_mean[v][b] += d;
        }
        const std::vector<double> d_alpha = gradient.gradient_of_means(table, d_mean);
        grad.assign(k, 0.0);
        for (int e = 0; e < entries; ++e) {
            // sample_table clamps to [0, 1]; the knots are in [0, 1], so the clamp is inactive.
            const int j = interp.left[e];
            grad[j] += (1.0 - interp.weight[e]) * d_alpha[e];
            if (interp.weight[e] > 0.0) grad[j + 1] += interp.weight[e] * d_alpha[e];
        }
        const double rough = roughness(knots, x, in.options.roughness, grad);
        const double objective = loss + mass + rough;
        ++out.calls;
        out.trace.push_back(objective);
        if (out.calls == 1) out.objective_start = objective;
        if (objective < best) {
            best = objective;
            out.tf = tf;
            out.table = table;
            out.histograms.clear();
            for (const auto& h : hs) out.histograms.push_back(h.visibility);
            out.objective = objective;
            out.loss = loss;
            out.mass_penalty = mass;
            out.roughness_penalty = rough;
        }
        if (in.progress) in.progress(1 + static_cast<std::uint64_t>(kGradientCallCost) * out.calls,
                                     static_cast<std::uint64_t>(in.options.max_evaluations));
        return {objective, loss, mass, rough};
    };

    nlopt::opt opt(algorithm_of(in.options.algorithm), static_cast<unsigned>(k));
    opt.set_lower_bounds(0.0);
    opt.set_upper_bounds(1.0);
    opt.set_maxeval(max_calls);
    opt.set_ftol_rel(1e-9);
    opt.set_xtol_rel(1e-7);
    using Callback = decltype(evaluate);
    // NLopt's L-BFGS may ask for one call past maxeval; the budget is a hard limit here.
    struct Context {
        Callback* evaluate;
        std::exception_ptr* failure;
        nlopt::opt* opt;
        const int* calls;
        int max_calls;
        bool budget_hit;
    } context{&evaluate, &failure, &opt, &out.calls, max_calls, false};
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>& grad, void* data) -> double {
            auto* c = static_cast<Context*>(data);
            if (*c->calls >= c->max_calls) {
                c->budget_hit = true;
                c->opt->force_stop();
                return std::numeric_limits<double>::infinity();
            }
            try {
                std::vector<double> g;
                const double f = (*c->evaluate)(x, g).objective;
                if (!grad.empty()) grad = g;
                return f;
            } catch (...) {
                *c->failure = std::current_exception();
                c->opt->force_stop();
                return std::numeric_limits<double>::infinity();
            }
        },
        &context);
    double f = 0.0;
    try {
        out.stop_reason = result_name(opt.optimize(p, f));
    } catch (const nlopt::roundoff_limited&) {
        out.stop_reason = "roundoff limited";
    } catch (const nlopt::forced_stop&) {
        out.stop_reason = "forced stop";
    } catch (const std::runtime_error& e) {
        if (failure) std::rethrow_exception(failure);
        out.stop_reason = std::string("nlopt: ") + e.what();
    }
    if (failure) std::rethrow_exception(failure);
    if (context.budget_hit) out.stop_reason = result_name(nlopt::MAXEVAL_REACHED);
    if (out.calls == 0) {  // NLopt stopped before any call: report the start
        std::vector<double> g;
        evaluate(p, g);
    }
    out.evaluations = static_cast<std::uint64_t>(kGradientCallCost) * out.calls;
    return out;
}

}  // namespace vh

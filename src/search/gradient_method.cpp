// Runs the gradient TF search for a SearchRequest and describes it in the report.
#include "search/gradient_method.hpp"

#include "core/error.hpp"

namespace vh {

GradientLossKind gradient_loss_for(const DistanceOptions& metric) {
    if (metric.metric == Metric::L1) return GradientLossKind::SmoothL1;
    if (metric.metric == Metric::L2) return GradientLossKind::L2;
    if (metric.metric == Metric::EmdHat) return GradientLossKind::EmdHat;
    throw UsageError("--method gradient minimises --metric l1 (smoothed), l2 or emd-hat, not " + metric_name(metric));
}

GradientSearchResult run_gradient_method(HistogramEngine& engine, const SearchRequest& q,
                                         const std::vector<View>& views,
                                         const std::vector<std::vector<double>>& goals, double increase_asked) {
    GradientSearchInput in;
    if (q.start_points) {
        in.start = *q.start_points;
    } else {
        for (int e = 0; e < q.start.entries; ++e)
            in.start.opacity.push_back({(e + 0.5) / q.start.entries, q.start.alpha[e]});
    }
    in.goals = goals;
    in.interval = q.interval;
    in.loss = gradient_loss_for(q.ga.metric);
    in.emd_hat = q.ga.metric;
    in.aggregate = q.aggregate;
    in.options = q.gradient;
    in.interval_factor = increase_asked;
    in.progress = q.progress;
    HistogramGradient gradient(engine, q.settings, views);
    return run_gradient_search(gradient, q.settings, in);
}

nlohmann::json gradient_report(const GradientOptions& o, const GradientSearchResult& r) {
    nlohmann::json knots = nlohmann::json::array();
    for (const OpacityPoint& p : r.tf.opacity) knots.push_back({p.x, p.alpha});
    return {{"algorithm", o.algorithm},
            {"control_points", r.tf.opacity.size()},
            {"max_control_points", o.max_control_points},
            {"knots", knots},
            {"roughness", o.roughness},
            {"mass_weight", o.mass_weight},
            {"max_evaluations", o.max_evaluations},
            {"call_cost_in_evaluations", kGradientCallCost},
            {"calls", r.calls},
            {"objective_start", r.objective_start},
            {"objective", r.objective},
            {"objective_parts", {{"loss", r.loss}, {"mass", r.mass_penalty}, {"roughness", r.roughness_penalty}}},
            {"stop", r.stop_reason},
            {"trace", r.trace}};
}

}  // namespace vh

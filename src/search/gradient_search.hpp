// `optimize --method gradient`: NLopt's bound-constrained quasi-Newton over a sparse piecewise-linear TF, with the
// adjoint gradients of the visibility histogram (render/gradient.hpp).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/gradient.hpp"
#include "search/goal.hpp"
#include "search/gradient_loss.hpp"
#include "search/multi_view.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

// The loss between a view's M and its goal: smoothed L1 (gradient_loss.hpp), squared L2, or EMD-hat with its
// subgradient from the solver's dual potentials (analysis/emd_hat.hpp).
enum class GradientLossKind { SmoothL1, L2, EmdHat };

// One value-and-gradient call costs one forward evaluation and one adjoint launch; bench/bench_gradient.cpp measures
// the two at 2.3-2.5 cached evaluations (docs/search.md), so a call is counted as 3 evaluations.
inline constexpr int kGradientCallCost = 3;

struct GradientOptions {
    int max_control_points = 16;  // K
    // lambda of the roughness term lambda * sum_j (h (s_j - s_{j-1}))^2 over the slopes s_j of the K-1 segments,
    // h = 1 / (K - 1) the mean knot spacing (dimensionless, 0 for a straight line).
    double roughness = 1e-3;
    // mu of mu * (sum_v m_I(M_v) / sum_v m_I(G_v) - 1)^2: the interval mass the goal asks for (the increase,
    // pooled over the views as multi_view_increase pools it).
    double mass_weight = 100.0;
    int max_evaluations = 120;  // budget per view: 1 for the start histogram + kGradientCallCost per call
    std::string algorithm = "lbfgs";  // lbfgs (NLOPT_LD_LBFGS), mma (NLOPT_LD_MMA), slsqp (NLOPT_LD_SLSQP)
};
// Throws UsageError naming the option for values out of range.
void validate(const GradientOptions& options);

// Knot positions in [0, 1]: 0 and 1; the interval's ends x0, x1 and the edges of the bins it meets (the goal changes
// there) with one shoulder a bin width outside each and the centres of the TF entries just outside the edges (a
// step at the edge); the start's points (evenly thinned when they do not fit); then
// the midpoint of the widest gap, repeatedly, up to K. Knots closer than half a TF entry merge.
std::vector<double> control_positions(const std::vector<double>& start_x, const Interval& interval, int bins,
                                      int entries, int max_points);

struct GradientSearchInput {
    TransferFunction start;                   // in normalised space (its colour is kept unchanged)
    std::vector<std::vector<double>> goals;   // M goal per view (the views of the HistogramGradient)
    Interval interval;
    GradientLossKind loss = GradientLossKind::SmoothL1;
    DistanceOptions emd_hat;  // the EMD-hat's alpha (loss EmdHat)
    Aggregate aggregate = Aggregate::Mean;  // of the per-view losses: mean, or max (the gradient of the largest view)
    GradientOptions options;
    // The first guess: the start's knots on the bins the interval meets (edges included) times this factor, clamped
    // to 1 (the increase asked; at low opacity M grows about in proportion to alpha). The others as the start.
    double interval_factor = 1.0;
    std::function<void(std::uint64_t, std::uint64_t)> progress;  // (evaluations so far, budget)
};

struct GradientSearchResult {
    TransferFunction tf;   // the knots with their opacities, the start's colour
    TfTable table;         // sample_table(tf): what the histograms were computed with
    std::vector<std::vector<double>> histograms;  // M of the result per view
    double objective_start = 0.0, objective = 0.0;
    double loss = 0.0, mass_penalty = 0.0, roughness_penalty = 0.0;  // parts of the result's objective
    int calls = 0;                  // value-and-gradient calls
    std::uint64_t evaluations = 0;  // kGradientCallCost * calls (per view; the start histogram is the caller's)
    std::string stop_reason;        // NLopt's result code
    std::vector<double> trace;      // objective of every call
};

GradientSearchResult run_gradient_search(HistogramGradient& gradient, const HistogramSettings& settings,
                                         const GradientSearchInput& input);

}  // namespace vh

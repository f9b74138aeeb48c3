// Pele & Werman's mass-aware EMD-hat on a line (ground distance |i - j| in bins), its value and its gradient.
#pragma once
#include <span>
#include <string>
#include <vector>

#include "analysis/distance.hpp"

namespace vh {

// EMD-hat(a, b) = min sum f_ij |i - j| + alpha (B - 1) |sum a - sum b|, f >= 0, sum_j f_ij <= a_i,
// sum_i f_ij <= b_j, sum f = min(sum a, sum b) (the partial-matching constraints of `emd`), NOT divided by the
// flow: in bins x mass. B = number of bins, so max d = B - 1. A metric for alpha >= 0.5 (options.alpha; default 1).
// For alpha >= 0.5 it equals the unbalanced transport LP  min sum f d + alpha (B-1) (unmatched mass of a and b),
// whose dual  max sum a_i u_i + sum b_j v_j,  u_i + v_j <= |i - j|,  u_i, v_j <= alpha (B-1)  gives the gradient.
struct EmdHatResult {
    double value = 0.0;         // EMD-hat, in the caller's units of mass x bins
    double transport = 0.0;     // the min sum f d part
    double mass_penalty = 0.0;  // alpha (B-1) |sum a - sum b|
    std::string method;         // "empty", "cdf", "line-partial" or "simplex" (how `transport` was computed)
    // A subgradient (the gradient where EMD-hat is differentiable): d value / d a_i and d value / d b_j, an
    // optimal solution (u, v) of the dual above, so value = sum a_i grad_a_i + sum b_j grad_b_j. Computed from the
    // exact 1D dual potential (emd_line.hpp) whatever options.solver says. At equal masses (a kink in the total
    // mass) the middle of the subdifferential along the total-mass direction is taken; where a is empty,
    // grad_a_i = the distance from i to b's nearest non-empty bin minus alpha (B-1) (the one-sided derivative of
    // adding mass) and grad_b = minus that; both empty: 0.
    std::vector<double> grad_a, grad_b;
    TransportStats stats;  // simplex counters (options.solver == Simplex only)
};

// Value and gradient. a and b: same bin count, finite, >= 0 (UsageError naming the bin otherwise).
// options.solver: Auto/Fast = the exact line paths (CDF, slope trick), Simplex = the transportation simplex.
EmdHatResult emd_hat_detailed(std::span<const double> a, std::span<const double> b, const DistanceOptions& options = {});
// The value alone (no gradient: the fastest path).
double emd_hat(std::span<const double> a, std::span<const double> b, const DistanceOptions& options = {});

}  // namespace vh

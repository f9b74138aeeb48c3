// Exact O(n) / O(n log n) EMD fast paths for 1D histograms with ground distance |i - j| (equal and unequal mass).
#pragma once
#include <span>

namespace vh {

// Optimal transport cost sum_i |P^_i - Q^_i| (cumulative sums, i < n-1): exact when sum p == sum q. O(n).
double line_transport_cost_equal(std::span<const double> p, std::span<const double> q);

// Optimal partial transport cost: all of the lighter histogram moved into the heavier one (each bin j of the
// heavier receives at most its mass), minimising sum f_ij |i - j|. Exact for any masses; O(n log n) worst case.
// A primal slope trick on a sorted array (O(n + shifts), shifts bounded by a budget of 24n + 1024) when the
// totals differ by at most 1024x, the dual potential greedy below otherwise or when the budget runs out.
// Both spans must have the same length, values finite and >= 0 (not checked here).
double line_transport_cost_partial(std::span<const double> p, std::span<const double> q);
// The same with the totals P = sum p, Q = sum q already known.
double line_transport_cost_partial(std::span<const double> p, std::span<const double> q, double P, double Q);
// The dual potential greedy alone (pairing heap, O(n log n); comparisons on separate prefix sums of p and q and a
// cancellation-free value, so a tiny histogram against a huge one keeps full relative accuracy). For tests.
double line_transport_cost_partial_potential(std::span<const double> p, std::span<const double> q, double P, double Q);
// The same, also writing the optimal dual potential phi (integer-valued, phi >= 0, |phi_{i+1} - phi_i| <= 1, one
// value per bin, phi.size() >= n) with cost = sum_i (p_i - q_i) phi_i, where p is the lighter histogram (the two are
// swapped internally when P > Q). EMD-hat's gradient is built from it (analysis/emd_hat.hpp).
double line_transport_potential_partial(std::span<const double> p, std::span<const double> q, double P, double Q,
                                        std::span<double> phi);

}  // namespace vh

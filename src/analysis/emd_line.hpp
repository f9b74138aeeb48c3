// Exact O(n) / O(n log n) EMD fast paths for 1D histograms with ground distance |i - j| (equal and unequal mass).
#pragma once
#include <span>

namespace vh {

// Optimal transport cost sum_i |P^_i - Q^_i| (cumulative sums, i < n-1): exact when sum p == sum q. O(n).
double line_transport_cost_equal(std::span<const double> p, std::span<const double> q);

// Optimal partial transport cost: all of the lighter histogram moved into the heavier one (each bin j of the
// heavier receives at most its mass), minimising sum f_ij |i - j|. Exact for any masses; O(n log n) worst case.
// Both spans must have the same length, values finite and >= 0 (not checked here).
double line_transport_cost_partial(std::span<const double> p, std::span<const double> q);
// The same with the totals P = sum p, Q = sum q already known.
double line_transport_cost_partial(std::span<const double> p, std::span<const double> q, double P, double Q);

}  // namespace vh

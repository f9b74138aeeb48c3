// The depth heuristic (docs/semantics.md, TF search): raise the interval's opacities, make the others depth-dependent (entry x slice).
#pragma once
#include <cstdint>
#include <vector>

#include "search/goal.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

// Slice weights w_k = 1 - c_k / c_0 with c_0 = sum_k n_k (every in-interval sample) and c_k = sum_{j > k} n_j
// (those behind slice k), for k = 0 .. K-1. All ones when c_0 = 0 (nothing to uncover).
std::vector<double> depth_weights(const std::vector<std::uint64_t>& slice_counts);

struct HeuristicResult {
    TfTable table;                 // TfRows::PerSlice, rows = K
    std::vector<double> weights;   // w_k
    double factor = 1.0;           // the factor applied inside the interval
};

// Entries meeting the interval (cell_meets over N entries) get min(1, factor * alpha) in every slice.
// more (the goal asks for more visibility there): the others get alpha * w_k in slice k (front slices clearer,
// back slices keep their opacity). Otherwise the others get min(1, alpha * max(1, 1/factor)) in every slice
// (the depth weights would uncover the interval, the opposite of what is asked). The start must be one row.
HeuristicResult depth_heuristic(const TfTable& start, const Interval& interval, double factor,
                                const std::vector<std::uint64_t>& slice_counts, bool more);

}  // namespace vh

// Transportation simplex (MODI, spanning-tree basis) for Rubner's partial-matching EMD between histograms.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace vh {

// How the initial basic feasible solution is built.
enum class EmdInit { Vogel, NorthWest };

struct TransportStats {
    std::int64_t pivots = 0;             // simplex iterations (entering cell, cycle, pivot)
    std::int64_t degenerate_pivots = 0;  // pivots with theta == 0
    std::int64_t bland_pivots = 0;       // pivots taken under the anti-cycling (Bland) rule
    int rows = 0, cols = 0;              // problem size including the dummy node
};

struct TransportFlow {
    int from = 0;   // supplier index (the caller's numbering); the dummy never appears
    int to = 0;     // consumer index
    double amount = 0.0;
};

struct TransportSolution {
    double cost = 0.0;  // sum of f_ij * c_ij over real cells (dummy cells cost 0)
    double flow = 0.0;  // sum of real f_ij = min(sum supply, sum demand)
    TransportStats stats;
    std::vector<TransportFlow> flows;  // the basic cells with positive flow (only when asked for)
};

struct TransportOptions {
    EmdInit init = EmdInit::Vogel;
    bool want_flows = false;
    // Consecutive degenerate pivots under Dantzig's rule before switching to Bland's rule.
    int degenerate_limit = 50;
};

// Partial transport on a line: supplier i sits at position xs[i], consumer j at ys[j], cost |xs[i] - ys[j]|.
// Positions must be sorted ascending and integral-valued (bin indices). Masses >= 0, finite.
// The side with less mass is fully matched; a dummy node at zero cost absorbs the difference.
TransportSolution transport_simplex_line(std::span<const double> xs, std::span<const double> supply,
                                         std::span<const double> ys, std::span<const double> demand,
                                         const TransportOptions& options = {});

// The same with an arbitrary non-negative cost matrix, row-major supply.size() x demand.size().
// O(rows*cols) memory and pricing: meant for small problems and as a test oracle.
TransportSolution transport_simplex_dense(std::span<const double> supply, std::span<const double> demand,
                                          std::span<const double> cost, const TransportOptions& options = {});

}  // namespace vh

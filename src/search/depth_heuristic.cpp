// Depth heuristic (docs/semantics.md, TF search): per-slice weights from the in-interval sample counts, and the 2D TF they give.
#include "search/depth_heuristic.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace vh {

std::vector<double> depth_weights(const std::vector<std::uint64_t>& n) {
    std::uint64_t total = 0;
    for (std::uint64_t v : n) total += v;
    std::vector<double> w(n.size(), 1.0);
    if (total == 0) return w;
    std::uint64_t behind = total;  // after the loop body for k: samples with j > k
    for (std::size_t k = 0; k < n.size(); ++k) {
        behind -= n[k];
        w[k] = 1.0 - static_cast<double>(behind) / static_cast<double>(total);
    }
    return w;
}

HeuristicResult depth_heuristic(const TfTable& start, const Interval& interval, double factor,
                                const std::vector<std::uint64_t>& slice_counts, bool more) {
    validate(start, "start transfer function");
    validate(interval);
    if (start.rows != 1) throw UsageError("the depth heuristic starts from a one-row (1D) TF");
    if (!(factor >= 0.0) || !std::isfinite(factor))
        throw UsageError("--factor must be a finite number >= 0 (got " + std::to_string(factor) + ")");
    if (slice_counts.empty()) throw UsageError("the depth heuristic needs at least one slice");
    HeuristicResult out;
    out.factor = factor;
    out.weights = depth_weights(slice_counts);
    const int n = start.entries, rows = static_cast<int>(slice_counts.size());
    out.table.entries = n;
    out.table.rows = rows;
    out.table.row_kind = TfRows::PerSlice;
    out.table.alpha.resize(static_cast<std::size_t>(n) * rows);
    for (int i = 0; i < n; ++i) {
        const double a = start.alpha[static_cast<std::size_t>(i)];
        const bool inside = cell_meets(i, n, interval);
        for (int k = 0; k < rows; ++k) {
            double v;
            if (inside) v = std::min(1.0, factor * a);
            else if (more) v = a * out.weights[static_cast<std::size_t>(k)];
            else if (factor >= 1.0) v = a;
            else v = factor > 0.0 ? std::min(1.0, a / factor) : (a > 0.0 ? 1.0 : 0.0);
            out.table.alpha[static_cast<std::size_t>(k) * n + i] = std::clamp(v, 0.0, 1.0);
        }
    }
    return out;
}

}  // namespace vh

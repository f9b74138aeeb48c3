// Intervals of normalised values and the histogram cells they meet.
#include "core/interval.hpp"

#include <cmath>

#include "core/error.hpp"

namespace vh {

void validate(const Interval& interval) {
    if (!std::isfinite(interval.x0) || !std::isfinite(interval.x1))
        throw UsageError("--interval: X0 and X1 must be finite numbers");
    if (interval.x0 < 0.0 || interval.x1 > 1.0)
        throw UsageError("--interval: X0 and X1 are normalised values and must lie in [0, 1] (got " +
                         std::to_string(interval.x0) + " " + std::to_string(interval.x1) + ")");
    if (interval.x0 > interval.x1)
        throw UsageError("--interval: X0 must not exceed X1 (got " + std::to_string(interval.x0) + " " +
                         std::to_string(interval.x1) + ")");
}

bool cell_meets(int i, int n, const Interval& interval) {
    const double lo = static_cast<double>(i) / n, hi = static_cast<double>(i + 1) / n;
    if (i == n - 1) return lo <= interval.x1;  // the last cell is closed: it holds x = 1
    return lo <= interval.x1 && hi > interval.x0;
}

std::vector<int> interval_bins(int bins, const Interval& interval) {
    std::vector<int> out;
    for (int b = 0; b < bins; ++b)
        if (cell_meets(b, bins, interval)) out.push_back(b);
    return out;
}

double interval_mass(const std::vector<double>& h, const Interval& interval) {
    double sum = 0.0;
    for (int b : interval_bins(static_cast<int>(h.size()), interval)) sum += h[static_cast<std::size_t>(b)];
    return sum;
}

}  // namespace vh

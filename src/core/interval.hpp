// A closed interval of normalised values and the histogram cells (bins, TF entries) it meets (docs/semantics.md, Goals).
#pragma once
#include <vector>

namespace vh {

// A closed interval [x0, x1] of normalised values, 0 <= x0 <= x1 <= 1.
struct Interval {
    double x0 = 0.0;
    double x1 = 1.0;
};
// Throws UsageError("--interval: ...") unless 0 <= x0 <= x1 <= 1 and both are finite.
void validate(const Interval& interval);

// Whether cell i of n equal cells of [0,1], the half-open range [i/n, (i+1)/n), meets the closed [x0, x1]:
// i/n <= x1 and (i+1)/n > x0. The last cell also holds x = 1 (values are clamped into it), so x0 = 1 meets it.
bool cell_meets(int i, int n, const Interval& interval);
// The bins b of B that meet the interval (never empty for a valid interval).
std::vector<int> interval_bins(int bins, const Interval& interval);
// Sum of h over the bins that meet the interval.
double interval_mass(const std::vector<double>& h, const Interval& interval);

}  // namespace vh

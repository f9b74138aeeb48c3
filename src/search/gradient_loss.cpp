// L2 and smoothed L1 losses with their gradients w.r.t. the histogram.
#include "search/gradient_loss.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace vh {

namespace {
void check_sizes(std::span<const double> mean, std::span<const double> goal) {
    if (mean.size() != goal.size())
        throw Error("loss: histogram has " + std::to_string(mean.size()) + " bins, goal " + std::to_string(goal.size()));
}
}  // namespace

LossGradient l2_loss(std::span<const double> mean, std::span<const double> goal) {
    check_sizes(mean, goal);
    LossGradient out;
    out.d_mean.resize(mean.size());
    for (std::size_t b = 0; b < mean.size(); ++b) {
        const double d = mean[b] - goal[b];
        out.value += d * d;
        out.d_mean[b] = 2.0 * d;
    }
    return out;
}

double smooth_l1_epsilon(std::span<const double> goal) {
    double peak = 0.0;
    for (double g : goal) peak = std::max(peak, g);
    return peak > 0.0 ? kSmoothL1Epsilon * peak : 1e-300;
}

LossGradient smooth_l1_loss(std::span<const double> mean, std::span<const double> goal) {
    check_sizes(mean, goal);
    const double eps = smooth_l1_epsilon(goal);
    LossGradient out;
    out.d_mean.resize(mean.size());
    for (std::size_t b = 0; b < mean.size(); ++b) {
        const double d = mean[b] - goal[b];
        const double r = std::hypot(d, eps);
        out.value += r - eps;
        out.d_mean[b] = d / r;
    }
    return out;
}

}  // namespace vh

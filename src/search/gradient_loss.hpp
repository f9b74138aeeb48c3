// Differentiable losses of a histogram against a goal, with dL/dM_b, for the gradient search.
#pragma once
#include <span>
#include <string>
#include <vector>

namespace vh {

struct LossGradient {
    double value = 0.0;
    std::vector<double> d_mean;  // dL/dM_b
};

// L2 (squared): sum_b (M_b - G_b)^2. (The `l2` metric is its square root; the square is smooth at 0.)
LossGradient l2_loss(std::span<const double> mean, std::span<const double> goal);
// Smoothed L1: sum_b sqrt((M_b - G_b)^2 + eps^2) - eps, with eps = kSmoothL1Epsilon * max_b G_b (1e-300 for an
// empty goal). It is within eps per bin of L1 and has a Lipschitz gradient.
inline constexpr double kSmoothL1Epsilon = 1e-2;
double smooth_l1_epsilon(std::span<const double> goal);
LossGradient smooth_l1_loss(std::span<const double> mean, std::span<const double> goal);

}  // namespace vh

// The plain double CPU adjoint of kernels/gradient.cl (the oracle): the cached runs expanded into single samples and
// differentiated with an explicit tape, independent of the kernel's run-length and suffix-sum formulas.
#pragma once
#include <vector>

#include "render/gradient.hpp"

namespace vh {

// S_b of `tf` over the runs, sample by sample in double (no fixed point).
std::vector<double> reference_sums(const HostRuns& runs, const TfTable& tf, double step_ratio);
// d/d alpha_e of sum_b d_sum[b] S_b: forward over each ray's samples recording T, then the reverse sweep.
std::vector<double> reference_gradient(const HostRuns& runs, const TfTable& tf, double step_ratio,
                                       const std::vector<double>& d_sum);

}  // namespace vh

// CPU adjoint over single samples (the oracle of the gradient kernel): a taped forward pass and its reverse sweep.
#include "render/gradient_reference.hpp"

#include <cmath>

namespace vh {

namespace {
// 1 - corrected alpha of one sample, (1 - alpha)^step, in double.
double keep_of(double alpha, double step_ratio) { return alpha >= 1.0 ? 0.0 : std::pow(1.0 - alpha, step_ratio); }
}  // namespace

std::vector<double> reference_sums(const HostRuns& h, const TfTable& tf, double step_ratio) {
    std::vector<double> sums(static_cast<std::size_t>(h.bins), 0.0);
    for (std::size_t ray = 0; ray + 1 < h.offsets.size(); ++ray) {
        double t = 1.0;
        for (std::uint64_t r = h.offsets[ray]; r < h.offsets[ray + 1]; ++r) {
            const int c = static_cast<int>(h.runs[r] >> 16), n = static_cast<int>(h.runs[r] & 0xffffu);
            const double k = keep_of(tf.alpha[h.class_entry[c]], step_ratio);
            for (int j = 0; j < n; ++j) {
                sums[h.class_bin[c]] += t * (1.0 - k);
                t *= k;
            }
        }
    }
    return sums;
}

std::vector<double> reference_gradient(const HostRuns& h, const TfTable& tf, double step_ratio,
                                       const std::vector<double>& d_sum) {
    const std::size_t classes = h.class_entry.size();
    std::vector<double> keep_bar(classes, 0.0);
    std::vector<int> tape_class;
    std::vector<double> tape_t;
    for (std::size_t ray = 0; ray + 1 < h.offsets.size(); ++ray) {
        tape_class.clear();
        tape_t.clear();
        double t = 1.0;
        for (std::uint64_t r = h.offsets[ray]; r < h.offsets[ray + 1]; ++r) {
            const int c = static_cast<int>(h.runs[r] >> 16), n = static_cast<int>(h.runs[r] & 0xffffu);
            const double k = keep_of(tf.alpha[h.class_entry[c]], step_ratio);
            for (int j = 0; j < n; ++j) {
                tape_class.push_back(c);
                tape_t.push_back(t);
                t *= k;
            }
        }
        // L = sum_j g_j T_j (1 - k_j), T_{j+1} = T_j k_j. t_bar = dL/dT_{j+1} while sweeping back.
        double t_bar = 0.0;
        for (std::size_t j = tape_class.size(); j-- > 0;) {
            const int c = tape_class[j];
            const double k = keep_of(tf.alpha[h.class_entry[c]], step_ratio), g = d_sum[h.class_bin[c]];
            keep_bar[c] += -g * tape_t[j] + t_bar * tape_t[j];
            t_bar = g * (1.0 - k) + t_bar * k;
        }
    }
    std::vector<double> alpha_bar(static_cast<std::size_t>(tf.entries), 0.0);
    for (std::size_t c = 0; c < classes; ++c) {
        const double a = tf.alpha[h.class_entry[c]];
        const double dk = step_ratio == 1.0 ? -1.0 : -step_ratio * std::pow(1.0 - std::min(a, 1.0 - 1e-12), step_ratio - 1.0);
        alpha_bar[h.class_entry[c]] += keep_bar[c] * dk;
    }
    return alpha_bar;
}

}  // namespace vh

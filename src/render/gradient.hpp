// Adjoint gradients of the visibility histogram w.r.t. the TF opacities, over the engine's per-view run caches.
#pragma once
#include <cstdint>
#include <vector>

#include "cl/kernel_config.hpp"
#include "render/histogram_engine.hpp"
#include "vh_types.h"

namespace vh {

// The runs of a view's cache on the host (for the CPU adjoint and tests): runs[r] = class << 16 | length.
struct HostRuns {
    std::vector<std::uint32_t> runs;
    std::vector<std::uint64_t> offsets;  // rays + 1
    std::vector<int> class_bin, class_entry;
    std::vector<std::uint64_t> counts;
    double fixed_scale = 1.0;
    int bins = 0;
};

// Per-class tables of a TF: alpha[c] = corrected alpha, keep[c] = 1 - it = (1 - alpha)^step, log_keep = log keep.
struct ClassTables {
    std::vector<double> alpha, keep, log_keep;
};
ClassTables class_tables(const TfTable& tf, const std::vector<int>& class_entry, double step_ratio);
// d keep / d alpha = -step (1 - alpha)^(step - 1); at alpha = 1 with step < 1 (an infinite slope) it is taken at
// alpha = 1 - 1e-12 so the result stays finite.
double d_keep_d_alpha(double alpha, double step_ratio);

// Holds the run caches of a set of views (taken from the engine once; the views share the histogram settings) and
// evaluates, for one 1D TF, the histograms of every view and the gradient of sum_v sum_b w_vb S_vb w.r.t. alpha.
class HistogramGradient {
public:
    // wide_pair_ids: 32-bit pair ids even where 16 bits would do (tests; taken anyway past 65536 pairs).
    HistogramGradient(HistogramEngine& engine, const HistogramSettings& settings, const std::vector<View>& views,
                      bool wide_pair_ids = false);

    // Histograms (S_b, C_b, M_b, ray_opacity_sum) of every view from the caches: kernels/gradient.cl pair_tables and
    // forward_sums (the sums of compute_many bit for bit).
    std::vector<ViewHistogram> evaluate(const TfTable& tf);
    // d/d alpha_e of sum_v sum_b d_sum[v][b] S_vb (d_sum = dL/dS): kernels/gradient.cl pair_tables and
    // backward_keep, per ray a forward sweep of T_r into cache-resident scratch and one backward pass (independent
    // of evaluate).
    std::vector<double> gradient_of_sums(const TfTable& tf, const std::vector<std::vector<double>>& d_sum);
    // The same for a loss of the means: dL/dS_b = dL/dM_b / C_b (0 for empty bins, whose M_b is 0 for every TF).
    std::vector<double> gradient_of_means(const TfTable& tf, const std::vector<std::vector<double>>& d_mean);

    std::size_t views() const { return caches_.size(); }
    const std::vector<std::uint64_t>& counts(std::size_t view) const { return caches_[view].counts; }
    HostRuns host_runs(std::size_t view);  // reads the view's runs back (tests, CPU adjoint)
    double last_forward_ms() const { return forward_ms_; }
    double last_gradient_ms() const { return gradient_ms_; }
    std::uint64_t forward_calls() const { return forward_calls_; }
    std::uint64_t gradient_calls() const { return gradient_calls_; }

private:
    struct ViewCache {
        HistogramEngine::RunCacheBuffers cache;
        std::vector<std::uint64_t> counts;
        View view;
        // The runs as ids of their distinct (class, length) pairs (ushort, or uint past 65536 pairs), and per pair
        // its key (class << 16 | length), bin and class; factor/step are pair_tables' per-TF tables.
        cl::Buffer pair_runs, pair_key, pair_bin, pair_class, factor, step;
        std::uint64_t pairs = 0;
        cl::Buffer scratch, item_grad, sums;  // scratch: T_r of one ray per work-item; sums: bins + opacity
        std::size_t items = 0;
        std::uint64_t scratch_stride = 0;  // doubles of scratch per work-item: the longest ray's runs
    };
    void check_tf(const TfTable& tf) const;
    VhGradientLaunch launch_of(const ViewCache& vc, bool with_step) const;

    ClRuntime& runtime_;
    KernelConfig config_;  // the engine's: rays per work-item and the launch range
    HistogramSettings settings_;
    std::vector<ViewCache> caches_;
    cl::Program program_;
    double forward_ms_ = 0.0, gradient_ms_ = 0.0;
    std::uint64_t forward_calls_ = 0, gradient_calls_ = 0;
};

}  // namespace vh

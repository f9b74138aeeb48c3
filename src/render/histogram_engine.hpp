// The OpenCL visibility-histogram engine: uploads a volume once, then computes histograms for TFs and views.
#pragma once
#include <optional>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "io/volume.hpp"
#include "render/histogram_types.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

struct EngineTiming {
    double upload_ms = 0.0;
    double kernel_ms = 0.0;
    double readback_ms = 0.0;
    std::uint64_t samples = 0;  // samples inside the box, summed over the views
};

class HistogramEngine {
public:
    // Without a config, the one suited to the device type (default_kernel_config).
    HistogramEngine(ClRuntime& runtime, const Volume& volume, std::optional<KernelConfig> config = std::nullopt);

    // All views in one launch. A per-view TF (TfRows::PerView) takes row min(i, rows-1) for view i.
    std::vector<ViewHistogram> compute(const TfTable& tf, const HistogramSettings& settings,
                                       const std::vector<View>& views);

    // One view, many TFs (a GA population): histograms in the order of `tfs`. Same results as calling compute per
    // TF; the engine may share the TF-independent work (geometry, counts) between them.
    std::vector<ViewHistogram> compute_many(const std::vector<TfTable>& tfs, const HistogramSettings& settings,
                                            const View& view);
    // Number of histogram evaluations since construction (for search reports).
    std::uint64_t evaluations() const { return evaluations_; }

    const EngineTiming& last_timing() const { return timing_; }
    const KernelConfig& config() const { return config_; }
    ClRuntime& runtime() { return runtime_; }
    const Volume& volume() const { return volume_; }
    // The value range a computation with `settings` uses (cached min/max of the volume by default).
    std::pair<double, double> value_range(const HistogramSettings& settings) const;

private:
    ClRuntime& runtime_;
    const Volume& volume_;
    KernelConfig config_;
    cl::Buffer volume_buffer_;
    std::pair<double, double> min_max_;
    EngineTiming timing_;
    std::uint64_t evaluations_ = 0;
};

// The (corrected alpha, 1 - corrected alpha) pairs the kernel reads, in double (rounded to float for float runs).
std::vector<double> corrected_tf_pairs(const TfTable& tf, double step_ratio);

}  // namespace vh

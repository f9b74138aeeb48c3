// The OpenCL visibility-histogram engine: uploads a volume once, then computes histograms for TFs and views.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "io/volume.hpp"
#include "render/histogram_types.hpp"
#include "render/view_geometry.hpp"
#include "tf/transfer_function.hpp"
#include "vh_types.h"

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
    // Many TFs on several views (a multi-view goal): result[t][v] equals compute_many(tfs, settings, views[v])[t]
    // bit for bit; all views' run caches are evaluated in one launch per batch of TFs (kernel
    // evaluate_population_views). Counts tfs.size() * views.size() evaluations.
    std::vector<std::vector<ViewHistogram>> compute_many_views(const std::vector<TfTable>& tfs,
                                                               const HistogramSettings& settings,
                                                               const std::vector<View>& views);
    // Number of histogram evaluations since construction (for search reports).
    std::uint64_t evaluations() const { return evaluations_; }

    const EngineTiming& last_timing() const { return timing_; }
    const KernelConfig& config() const { return config_; }
    ClRuntime& runtime() { return runtime_; }
    const Volume& volume() const { return volume_; }
    // The volume on the device (uploaded once), for other kernels over the same volume.
    const cl::Buffer& volume_buffer() const { return volume_buffer_; }
    // The value range a computation with `settings` uses (cached min/max of the volume by default).
    std::pair<double, double> value_range(const HistogramSettings& settings) const;

    // Benchmark ceiling: the same rays and sampling with no histogram (kernel `sample_only`); milliseconds.
    double sample_only_ms(const HistogramSettings& settings, const View& view);

    // The per-view run cache of compute_many: how it was built (for benches and docs).
    struct RunCacheInfo {
        std::uint64_t rays = 0, runs = 0, samples = 0;
        int classes = 0;
        double build_ms = 0.0;
    };
    std::optional<RunCacheInfo> run_cache_info() const;
    // Whether compute_many can use the run cache for these settings/TFs (else it loops over compute).
    bool run_cache_applies(const std::vector<TfTable>& tfs, const HistogramSettings& settings) const;
    // The run cache of one view for other kernels over it (kernels/gradient.cl); built when it does not match.
    // The buffers are shared handles: they stay valid after the engine moves on to another view.
    struct RunCacheBuffers {
        cl::Buffer runs, offsets, class_bin;
        std::vector<int> class_bin_host, class_entry;
        std::vector<std::uint64_t> counts;  // C_b
        std::uint64_t rays = 0, runs_total = 0;
        int classes = 0;
        double fixed_scale = 1.0;
    };
    RunCacheBuffers run_cache_buffers(const HistogramSettings& settings, const View& view);

private:
    struct RunCache;
    void build_run_cache(const HistogramSettings& settings, const View& view);
    std::vector<ViewHistogram> evaluate_runs(const std::vector<TfTable>& tfs, const HistogramSettings& settings,
                                             const View& view, std::size_t first, std::size_t count);
    int fixed_bits_for(const ViewGeometry& geometry) const;
    // The global NDRange of the tiled kernels for `views` views of this grid.
    cl::NDRange tile_items(const ViewGeometry& geometry, std::size_t views) const;
    // Pairs (entry, bin) per voxel value for the VH_CLASS_LUT kernels; a two-element placeholder otherwise.
    std::vector<cl_ushort> value_class_table(const HistogramSettings& settings) const;
    VhLaunch launch_for(const ViewGeometry& geometry, const HistogramSettings& settings, double fixed_scale) const;

    ClRuntime& runtime_;
    const Volume& volume_;
    KernelConfig config_;
    cl::Buffer volume_buffer_;
    std::pair<double, double> min_max_;
    EngineTiming timing_;
    std::uint64_t evaluations_ = 0;
    std::shared_ptr<RunCache> run_cache_;
    struct MultiViewCache;  // the run caches of several views, concatenated (compute_many_views)
    std::shared_ptr<MultiViewCache> multi_view_cache_;
    void build_multi_view_cache(const HistogramSettings& settings, const std::vector<View>& views);
};

// The (corrected alpha, 1 - corrected alpha) pairs the kernel reads, in double (rounded to float for float runs).
std::vector<double> corrected_tf_pairs(const TfTable& tf, double step_ratio);

}  // namespace vh

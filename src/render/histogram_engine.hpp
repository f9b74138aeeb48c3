// The OpenCL visibility-histogram engine: computes histograms for TFs and views over one device volume.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "core/progress.hpp"
#include "core/tf_table.hpp"
#include "core/volume.hpp"
#include "render/count_cache.hpp"
#include "render/cpu_reference.hpp"
#include "render/device_volume.hpp"
#include "render/run_cache.hpp"
#include "render/single_tf.hpp"
#include "render/view_geometry.hpp"
#include "tf/transfer_function.hpp"
#include "vh_types.h"

namespace vh {

struct VisibilitySums;

struct EngineTiming {
    double upload_ms = 0.0;
    double kernel_ms = 0.0;
    double readback_ms = 0.0;
    std::uint64_t samples = 0;  // samples inside the box, summed over the views
    int launches = 0;           // kernel launches of the last compute (its chunks, KernelConfig::chunk_samples)
    // compute(): of those, the samples read from the volume (the rest were counted by brick, docs/semantics.md
    // "Adaptive marching") and the samples composited (opacity > 0 on a live ray).
    std::uint64_t samples_sampled = 0, samples_composited = 0;
    // compute(): the counts came from the count cache (KernelConfig::count_cache) and the march made the sums alone.
    bool counts_cached = false;
    // compute() with cached counts: the share of bricks clear for the TF (render/visibility.hpp, clear_brick_share).
    double clear_brick_share = 0.0;
};

class HistogramEngine {
public:
    // Uploads `volume` itself. Without a config, the one suited to the device type (default_kernel_config).
    HistogramEngine(ClRuntime& runtime, const Volume& volume, std::optional<KernelConfig> config = std::nullopt);
    // Shares a volume already on the device (with a renderer, slice counts, other engines).
    explicit HistogramEngine(std::shared_ptr<const DeviceVolume> volume, std::optional<KernelConfig> config = std::nullopt);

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
    // Where compute reports rays done of views x W x H after each launch chunk (null: nowhere). Not owned; it must
    // outlive the computations, or be reset to null.
    void set_progress(ProgressSink* sink) { progress_ = sink; }

    // Number of histogram evaluations since construction (for search reports).
    std::uint64_t evaluations() const { return evaluations_; }
    // Counts evaluations done elsewhere for this run (other MPI ranks' share of a batch: src/dist).
    void add_evaluations(std::uint64_t count) { evaluations_ += count; }

    const EngineTiming& last_timing() const { return timing_; }
    // The TF-independent counts of earlier computes, reused by compute for every later TF with the same views and
    // sampling settings (KernelConfig::count_cache).
    const CountCache& count_cache() const { return count_cache_; }
    const KernelConfig& config() const { return config_; }
    ClRuntime& runtime() const { return device_volume_->runtime(); }
    const Volume& volume() const { return device_volume_->volume(); }
    // The volume on the device (uploaded once), for other kernels over the same volume.
    const std::shared_ptr<const DeviceVolume>& device_volume() const { return device_volume_; }
    // The value range a computation with `settings` uses (cached min/max of the volume by default).
    std::pair<double, double> value_range(const HistogramSettings& settings) const;

    // Benchmark ceiling: the same rays and sampling with no histogram (kernel `sample_only`); milliseconds.
    double sample_only_ms(const HistogramSettings& settings, const View& view);

    using RunCacheInfo = vh::RunCacheInfo;
    // The per-view run cache of compute_many: how it was built (for benches and docs).
    std::optional<RunCacheInfo> run_cache_info() const;
    // Device bytes of the caches this engine holds of its own (the run cache and its one-TF compaction); the volume
    // is shared and not counted.
    std::uint64_t cached_device_bytes() const;
    // Whether compute_many can use the run cache for these settings/TFs (else it loops over compute).
    bool run_cache_applies(const std::vector<TfTable>& tfs, const HistogramSettings& settings) const;
    // The run cache of `view` for `settings`, built when the last one does not match (for kernels over the cache).
    const RunCache& run_cache(const HistogramSettings& settings, const View& view);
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
    // The steps of compute.
    void check_inputs(const TfTable& tf, const HistogramSettings& settings) const;
    std::vector<ViewHistogram> histograms_from_sums(const VisibilitySums& sums, const std::vector<View>& views,
                                                    const HistogramSettings& settings, double fixed_scale);
    // One population launch of compute_many.
    std::vector<ViewHistogram> evaluate_runs(const std::vector<TfTable>& tfs, const View& view, std::size_t first,
                                             std::size_t count);

    std::shared_ptr<const DeviceVolume> device_volume_;
    KernelConfig config_;
    EngineTiming timing_;
    std::uint64_t evaluations_ = 0;
    ProgressSink* progress_ = nullptr;
    std::shared_ptr<const RunCache> run_cache_;
    std::shared_ptr<const SingleTfCache> single_tf_cache_;  // run_cache_ compacted for one-TF calls (single_tf.cl)
    bool single_tf_tried_ = false;                          // compaction of run_cache_ attempted
    std::shared_ptr<const MultiViewRunCache> multi_view_cache_;  // compute_many_views
    CountCache count_cache_;                                     // compute
};

}  // namespace vh

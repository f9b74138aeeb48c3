// Visibility histograms on the device: per-view geometry in double on the host, one launch for all views
// (render/visibility.cpp), or many TFs at one view over the run cache (render/run_cache.cpp, render/population.cpp).
#include "render/histogram_engine.hpp"

#include <cmath>

#include "core/error.hpp"
#include "render/kernel_view.hpp"
#include "render/plan.hpp"
#include "render/population.hpp"
#include "render/visibility.hpp"

namespace vh {

namespace {

KernelConfig config_for(const DeviceVolume& volume, std::optional<KernelConfig> config) {
    KernelConfig out = config ? *config : device_kernel_config(volume.runtime().info().type);
    if (!volume.runtime().info().fp64) out.double_accumulation = false;
    return out;
}

int tf_row_kind(TfRows rows) {
    return rows == TfRows::Single ? VH_TF_SINGLE : rows == TfRows::PerSlice ? VH_TF_PER_SLICE : VH_TF_PER_VIEW;
}

}  // namespace

HistogramEngine::HistogramEngine(ClRuntime& runtime, const Volume& volume, std::optional<KernelConfig> config)
    : HistogramEngine(upload_volume(runtime, volume), config) {}

HistogramEngine::HistogramEngine(std::shared_ptr<const DeviceVolume> volume, std::optional<KernelConfig> config)
    : device_volume_(std::move(volume)), config_(config_for(*device_volume_, config)) {
    timing_.upload_ms = device_volume_->upload_ms();
}

std::pair<double, double> HistogramEngine::value_range(const HistogramSettings& settings) const {
    return device_volume_->value_range(settings.range);
}

void HistogramEngine::check_inputs(const TfTable& tf, const HistogramSettings& settings) const {
    validate(settings);
    validate(tf, "transfer function");
    if (tf.entries != settings.tf_entries)
        throw UsageError("TF table has " + std::to_string(tf.entries) + " entries, settings ask for " +
                         std::to_string(settings.tf_entries));
}

std::vector<ViewHistogram> HistogramEngine::compute(const TfTable& tf, const HistogramSettings& settings,
                                                    const std::vector<View>& views) {
    check_inputs(tf, settings);
    if (views.empty()) return {};
    // Geometry: W, H, K are the same for every view (they depend on |E| only).
    const Volume& vol = volume();
    VisibilityInputs in;
    in.views.resize(views.size());
    ViewGeometry g0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        const ViewGeometry g = make_view_geometry(vol, views[i], settings.step, settings.ray_spacing);
        if (i == 0) g0 = g;
        in.views[i] = kernel_view(g, vol, static_cast<int>(i));
    }
    const double fixed_scale = std::ldexp(1.0, fixed_bits_for(g0, config_.max_fixed_bits));
    const std::pair<double, double> range = value_range(settings);
    in.launch = sampling_launch(vol, g0, settings, range, fixed_scale);
    in.launch.tf_rows = tf.rows;
    in.launch.tf_row_kind = tf_row_kind(tf.row_kind);
    in.tf_pairs = corrected_tf_pairs(tf, settings.step);
    in.class_table = value_class_table(vol, settings, range, config_);
    in.alpha_prefix = alpha_prefix_table(in.tf_pairs, tf.entries, tf.rows, tf.row_kind == TfRows::PerSlice,
                                         config_.double_accumulation);

    // Counts are TF-independent: a second TF with the same views and sampling settings reuses them, and the march
    // makes the sums alone (VisibilityInputs::sums_only), skipping clear bricks and stopping rays at T = 0.
    CountCache::Key key;
    const std::vector<std::uint64_t>* cached = nullptr;
    if (config_.count_cache) {
        key = CountCache::key_of(in, settings.interpolation, config_.double_accumulation);
        cached = count_cache_.find(key);
    }
    // It pays where most bricks are clear for the TF (KernelConfig::sums_only_min_clear); elsewhere the counting
    // march (the packet kernel on CPUs) is faster, and gives the same histograms.
    timing_.clear_brick_share = cached ? clear_brick_share(*device_volume_, config_, settings.interpolation, in) : 0.0;
    in.sums_only = cached != nullptr && sums_only_choice(config_, timing_.clear_brick_share).choice == "sums-only";
    VisibilitySums sums = run_visibility_histogram(*device_volume_, config_, settings.interpolation, in, progress_);
    if (in.sums_only) sums.counts = *cached;
    else if (config_.count_cache && !cached) count_cache_.store(std::move(key), sums.counts);
    timing_.counts_cached = in.sums_only;
    timing_.upload_ms = sums.upload_ms;
    timing_.kernel_ms = sums.kernel_ms;
    timing_.readback_ms = sums.readback_ms;
    timing_.launches = sums.launches;
    return histograms_from_sums(sums, views, settings, fixed_scale);
}

std::vector<ViewHistogram> HistogramEngine::histograms_from_sums(const VisibilitySums& sums,
                                                                 const std::vector<View>& views,
                                                                 const HistogramSettings& settings,
                                                                 double fixed_scale) {
    const std::size_t nviews = views.size(), bins = static_cast<std::size_t>(settings.bins);
    std::vector<ViewHistogram> out(nviews);
    evaluations_ += nviews;
    timing_.samples = timing_.samples_sampled = timing_.samples_composited = 0;
    for (std::size_t v = 0; v < nviews; ++v) {
        timing_.samples_sampled += sums.extras[v * VH_EXTRA_COUNT + VH_EXTRA_SAMPLED];
        timing_.samples_composited += sums.extras[v * VH_EXTRA_COUNT + VH_EXTRA_COMPOSITED];
        ViewHistogram& h = out[v];
        h.view = views[v];
        h.visibility_sum.resize(bins);
        h.count.resize(bins);
        for (std::size_t b = 0; b < bins; ++b) {
            h.visibility_sum[b] = static_cast<double>(sums.sums[v * bins + b]) / fixed_scale;
            h.count[b] = sums.counts[v * bins + b];
            timing_.samples += h.count[b];
        }
        h.ray_opacity_sum = static_cast<double>(sums.extras[v * VH_EXTRA_COUNT + VH_EXTRA_OPACITY]) / fixed_scale;
        h.terminated_rays = sums.extras[v * VH_EXTRA_COUNT + VH_EXTRA_TERMINATED];
        h.ert_bound = settings.ert * static_cast<double>(h.terminated_rays);
        finish_means(h);
    }
    return out;
}

double HistogramEngine::sample_only_ms(const HistogramSettings& settings, const View& view) {
    const Volume& vol = volume();
    const ViewGeometry g = make_view_geometry(vol, view, settings.step, settings.ray_spacing);
    const VhLaunch launch = sampling_launch(vol, g, settings, value_range(settings), 1.0);
    return run_sample_only(*device_volume_, config_, settings.interpolation, kernel_view(g, vol, 0), launch);
}

std::optional<RunCacheInfo> HistogramEngine::run_cache_info() const {
    if (!run_cache_) return std::nullopt;
    return run_cache_->info;
}

std::uint64_t HistogramEngine::cached_device_bytes() const {
    std::uint64_t bytes = 0;
    if (run_cache_) bytes += run_cache_->info.runs * sizeof(cl_uint) + (run_cache_->info.rays + 1) * sizeof(cl_ulong);
    if (single_tf_cache_) bytes += single_tf_cache_->bytes;
    return bytes;
}

bool HistogramEngine::run_cache_applies(const std::vector<TfTable>& tfs, const HistogramSettings& settings) const {
    for (const TfTable& tf : tfs)
        if (tf.rows != 1 || tf.entries != settings.tf_entries) return false;
    return run_cache_fits(runtime().info(), config_, settings);
}

const RunCache& HistogramEngine::run_cache(const HistogramSettings& settings, const View& view) {
    const std::pair<double, double> range = value_range(settings);
    if (!run_cache_ || !run_cache_->matches(settings, view, range)) {
        single_tf_cache_.reset();
        single_tf_tried_ = false;
        run_cache_ = build_run_cache(*device_volume_, config_, settings, view, range);
    }
    return *run_cache_;
}

HistogramEngine::RunCacheBuffers HistogramEngine::run_cache_buffers(const HistogramSettings& settings,
                                                                   const View& view) {
    validate(settings);
    const RunCache& c = run_cache(settings, view);
    return {c.runs, c.offsets, c.class_bin_buffer, c.partition.class_bin, c.partition.class_entry, c.counts,
            c.info.rays, c.info.runs, c.partition.classes, c.fixed_scale};
}

std::vector<ViewHistogram> HistogramEngine::evaluate_runs(const std::vector<TfTable>& tfs, const View& view,
                                                          std::size_t first, std::size_t count) {
    const RunCache& cache = *run_cache_;
    if (count == 1 && config_.single_tf_path && !single_tf_tried_) {
        single_tf_tried_ = true;
        single_tf_cache_ = compact_run_cache(*device_volume_, cache);
    }
    const PopulationSums sums = count == 1 && config_.single_tf_path && single_tf_cache_
                                    ? run_single_tf(*device_volume_, config_, cache, *single_tf_cache_, tfs[first])
                                    : run_population(*device_volume_, config_, cache, tfs, first, count);
    timing_.kernel_ms = sums.kernel_ms;
    timing_.samples = cache.info.samples * count;
    const std::size_t bins = static_cast<std::size_t>(cache.settings.bins);
    std::vector<ViewHistogram> out(count);
    for (std::size_t p = 0; p < count; ++p) {
        ViewHistogram& h = out[p];
        h.view = view;
        h.count = cache.counts;
        h.visibility_sum.resize(bins);
        for (std::size_t b = 0; b < bins; ++b)
            h.visibility_sum[b] = static_cast<double>(sums.sums[b * sums.lanes + p]) / cache.fixed_scale;
        h.ray_opacity_sum = static_cast<double>(sums.opacity[p]) / cache.fixed_scale;
        finish_means(h);
    }
    evaluations_ += count;
    return out;
}

std::vector<ViewHistogram> HistogramEngine::compute_many(const std::vector<TfTable>& tfs,
                                                         const HistogramSettings& settings, const View& view) {
    validate(settings);
    for (const TfTable& tf : tfs) validate(tf, "transfer function");
    std::vector<ViewHistogram> out;
    out.reserve(tfs.size());
    if (!run_cache_applies(tfs, settings)) {
        for (const TfTable& tf : tfs) out.push_back(compute(tf, settings, {view}).front());
        return out;
    }
    run_cache(settings, view);
    const std::size_t per_launch = population_per_launch(config_, settings.bins, runtime().info().local_memory / 2);
    for (std::size_t first = 0; first < tfs.size(); first += per_launch) {
        auto part = evaluate_runs(tfs, view, first, std::min(per_launch, tfs.size() - first));
        for (auto& h : part) out.push_back(std::move(h));
    }
    return out;
}

std::vector<std::vector<ViewHistogram>> HistogramEngine::compute_many_views(const std::vector<TfTable>& tfs,
                                                                            const HistogramSettings& settings,
                                                                            const std::vector<View>& views) {
    validate(settings);
    for (const TfTable& tf : tfs) validate(tf, "transfer function");
    if (views.empty()) throw UsageError("compute_many_views needs at least one view");
    std::vector<std::vector<ViewHistogram>> out(tfs.size());
    if (!run_cache_applies(tfs, settings)) {
        for (std::size_t t = 0; t < tfs.size(); ++t) out[t] = compute(tfs[t], settings, views);  // one launch per TF
        return out;
    }
    const std::pair<double, double> range = value_range(settings);
    if (!multi_view_cache_ || !multi_view_cache_->matches(settings, views, range)) {
        multi_view_cache_.reset();
        std::vector<std::shared_ptr<const RunCache>> caches;
        for (const View& v : views) caches.push_back(build_run_cache(*device_volume_, config_, settings, v, range));
        multi_view_cache_ = concatenate_run_caches(*device_volume_, config_, std::move(caches));
    }
    const MultiViewRunCache& mv = *multi_view_cache_;
    const std::size_t bins = static_cast<std::size_t>(settings.bins), nviews = views.size();
    const std::size_t per_launch = population_per_launch(config_, settings.bins, runtime().info().local_memory / 2);
    for (std::size_t first = 0; first < tfs.size(); first += per_launch) {
        const std::size_t count = std::min(per_launch, tfs.size() - first);
        const PopulationSums sums = run_population_views(*device_volume_, config_, mv, tfs, first, count);
        timing_.kernel_ms = sums.kernel_ms;
        timing_.samples = 0;
        for (std::size_t v = 0; v < nviews; ++v) {
            const RunCache& c = *mv.caches[v];
            timing_.samples += c.info.samples * count;
            const std::uint64_t* s = sums.sums.data() + v * bins * sums.lanes;
            for (std::size_t p = 0; p < count; ++p) {
                ViewHistogram h;
                h.view = views[v];
                h.count = c.counts;
                h.visibility_sum.resize(bins);
                for (std::size_t b = 0; b < bins; ++b)
                    h.visibility_sum[b] = static_cast<double>(s[b * sums.lanes + p]) / c.fixed_scale;
                h.ray_opacity_sum = static_cast<double>(sums.opacity[v * sums.lanes + p]) / c.fixed_scale;
                finish_means(h);
                out[first + p].push_back(std::move(h));
            }
        }
        evaluations_ += count * nviews;
    }
    return out;
}

}  // namespace vh

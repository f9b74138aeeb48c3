// Host side of kernels/gradient.cl: per-view run caches held for one optimisation, forward sums and adjoint launches.
#include "render/gradient.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "cl/cl_error.hpp"
#include "cl/kernel_launch.hpp"
#include "core/error.hpp"
#include "render/cpu_reference.hpp"

namespace vh {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
// pair_tables: VH_LANES pairs per work-item.
LaunchRange pair_range(std::uint64_t pairs, const KernelConfig& config) {
    LaunchRange range;
    range.global[0] = static_cast<std::size_t>((pairs + config.population_lanes - 1) / config.population_lanes);
    return range;
}
LaunchRange item_range(std::size_t items) {
    LaunchRange range;
    range.global[0] = std::max<std::size_t>(1, items);
    return range;
}
}  // namespace

ClassTables class_tables(const TfTable& tf, const std::vector<int>& class_entry, double step_ratio) {
    ClassTables t;
    t.alpha.resize(class_entry.size());
    t.keep.resize(class_entry.size());
    t.log_keep.resize(class_entry.size());
    for (std::size_t c = 0; c < class_entry.size(); ++c) {
        const double a = tf.alpha[class_entry[c]];
        // Same arithmetic as HistogramEngine::evaluate_runs, so forward sums match compute_many.
        const double log_through = a >= 1.0 ? -INFINITY : step_ratio * std::log1p(-a);
        t.log_keep[c] = log_through;
        t.keep[c] = std::exp(log_through);
        t.alpha[c] = corrected_opacity(a, step_ratio);
    }
    return t;
}

double d_keep_d_alpha(double alpha, double step_ratio) {
    if (step_ratio == 1.0) return -1.0;
    const double a = step_ratio < 1.0 ? std::min(alpha, 1.0 - 1e-12) : alpha;
    if (a >= 1.0) return 0.0;  // step > 1: (1 - alpha)^(step - 1) -> 0
    return -step_ratio * std::exp((step_ratio - 1.0) * std::log1p(-a));
}

HistogramGradient::HistogramGradient(HistogramEngine& engine, const HistogramSettings& settings,
                                     const std::vector<View>& views, bool wide_pair_ids)
    : runtime_(engine.runtime()), config_(engine.config()), settings_(settings) {
    if (views.empty()) throw UsageError("the gradient needs at least one view");
    if (!engine.run_cache_applies({}, settings))
        throw UsageError("the gradient method needs the run cache: a device with fp64, --ert 0 and bins + entries < 65536");
    bool wide_ids = wide_pair_ids;
    std::vector<std::vector<cl_uint>> pair_ids(views.size());
    for (std::size_t v = 0; v < views.size(); ++v) {
        ViewCache vc;
        vc.view = views[v];
        vc.cache = engine.run_cache_buffers(settings, views[v]);
        vc.counts = vc.cache.counts;
        vc.items = population_range(config_, vc.cache.rays).global[0];
        // The runs and offsets read once: the runs compacted to pair ids, the offsets give the longest ray (the T_r
        // scratch of backward_keep, one ray at a time per work-item).
        std::vector<std::uint64_t> offsets(vc.cache.rays + 1);
        std::vector<cl_uint> runs(vc.cache.runs_total);
        cl_call(runtime_, "clEnqueueReadBuffer(run cache)", [&] {
            auto& q = runtime_.queue();
            if (!runs.empty())
                q.enqueueReadBuffer(vc.cache.runs, CL_FALSE, 0, runs.size() * sizeof(cl_uint), runs.data());
            q.enqueueReadBuffer(vc.cache.offsets, CL_TRUE, 0, offsets.size() * sizeof(cl_ulong), offsets.data());
        });
        for (std::size_t r = 0; r + 1 < offsets.size(); ++r)
            vc.scratch_stride = std::max(vc.scratch_stride, offsets[r + 1] - offsets[r]);
        vc.scratch_stride = std::max<std::uint64_t>(1, vc.scratch_stride);
        if (vc.scratch_stride > static_cast<std::uint64_t>(std::numeric_limits<vh_int>::max()))
            throw Error("gradient: a ray of " + std::to_string(vc.scratch_stride) + " runs is too long");
        // Pair ids in order of first appearance (deterministic).
        std::unordered_map<std::uint32_t, std::uint32_t> id_of;
        std::vector<cl_uint> keys;
        std::vector<cl_uint>& ids = pair_ids[v];
        ids.resize(runs.size());
        for (std::size_t r = 0; r < runs.size(); ++r) {
            const auto [it, added] = id_of.try_emplace(runs[r], static_cast<std::uint32_t>(keys.size()));
            if (added) keys.push_back(runs[r]);
            ids[r] = it->second;
        }
        vc.pairs = keys.size();
        if (vc.pairs > static_cast<std::uint64_t>(std::numeric_limits<vh_int>::max()))
            throw Error("gradient: " + std::to_string(vc.pairs) + " run pairs are too many");
        wide_ids = wide_ids || vc.pairs > 65536;
        if (keys.empty()) keys.push_back(1);  // a valid (unused) pair, so that no buffer is empty
        std::vector<cl_ushort> bins(keys.size()), classes(keys.size());
        for (std::size_t p = 0; p < keys.size(); ++p) {
            classes[p] = static_cast<cl_ushort>(keys[p] >> 16);
            bins[p] = static_cast<cl_ushort>(vc.cache.class_bin_host[keys[p] >> 16]);
        }
        vc.pair_key = input_buffer(runtime_, keys, "gradient run pairs");
        vc.pair_bin = input_buffer(runtime_, bins, "gradient pair bins");
        vc.pair_class = input_buffer(runtime_, classes, "gradient pair classes");
        vc.factor = output_buffer(runtime_, keys.size() * 2 * sizeof(cl_double), "gradient pair factors");
        vc.step = output_buffer(runtime_, keys.size() * 4 * sizeof(cl_double), "gradient pair steps");
        const std::size_t items = std::max<std::size_t>(1, vc.items);
        // Two rays' T_r per work-item (backward_keep walks two rays at a time).
        vc.scratch = output_buffer(runtime_, items * 2 * vc.scratch_stride * sizeof(double), "gradient scratch");
        vc.item_grad = output_buffer(runtime_, items * vc.cache.classes * sizeof(double), "gradient item sums");
        vc.sums = output_buffer(runtime_, (settings.bins + 1) * sizeof(cl_ulong), "gradient sums");
        caches_.push_back(std::move(vc));
    }
    for (std::size_t v = 0; v < views.size(); ++v) {
        std::vector<cl_uint>& ids = pair_ids[v];
        if (ids.empty()) ids.push_back(0);
        if (wide_ids) {
            caches_[v].pair_runs = input_buffer(runtime_, ids, "gradient pair ids");
        } else {
            const std::vector<cl_ushort> narrow(ids.begin(), ids.end());
            caches_[v].pair_runs = input_buffer(runtime_, narrow, "gradient pair ids");
        }
    }
    program_ = runtime_.program("gradient.cl", gradient_build_options(config_, wide_ids));
}

// The launch constants of one view's cache; fixed_scale is 2^s, exact in float.
VhGradientLaunch HistogramGradient::launch_of(const ViewCache& vc, bool with_step) const {
    return {static_cast<vh_int>(vc.cache.rays), static_cast<vh_int>(settings_.bins), static_cast<vh_int>(vc.cache.classes),
            static_cast<vh_float>(vc.cache.fixed_scale), static_cast<vh_int>(vc.scratch_stride),
            static_cast<vh_int>(vc.pairs), with_step ? 1 : 0};
}

void HistogramGradient::check_tf(const TfTable& tf) const {
    validate(tf, "transfer function");
    if (tf.rows != 1 || tf.entries != settings_.tf_entries)
        throw UsageError("the gradient path takes a one-row TF of " + std::to_string(settings_.tf_entries) + " entries");
}

std::vector<ViewHistogram> HistogramGradient::evaluate(const TfTable& tf) {
    check_tf(tf);
    const std::size_t bins = static_cast<std::size_t>(settings_.bins);
    ClassTables tables = class_tables(tf, caches_.front().cache.class_entry, settings_.step);
    std::vector<std::vector<cl_ulong>> sums(caches_.size(), std::vector<cl_ulong>(bins + 1));
    const auto t0 = Clock::now();
    const cl::Buffer alpha_buffer = input_buffer(runtime_, tables.alpha, "gradient alpha");
    const cl::Buffer keep_buffer = input_buffer(runtime_, tables.keep, "gradient keep");
    const cl::Buffer log_buffer = input_buffer(runtime_, tables.log_keep, "gradient log keep");
    cl_call(runtime_, "forward_sums", [&] {
        auto& q = runtime_.queue();
        // All views enqueued before one wait: the device works through them back to back.
        for (std::size_t v = 0; v < caches_.size(); ++v) {
            ViewCache& vc = caches_[v];
            const VhGradientLaunch launch = launch_of(vc, false);
            q.enqueueFillBuffer(vc.sums, cl_ulong{0}, 0, (bins + 1) * sizeof(cl_ulong));
            if (vc.pairs > 0) {
                KernelLaunch(runtime_, program_, "pair_tables")
                    .args(launch, vc.pair_key, alpha_buffer, keep_buffer, log_buffer, vc.pair_bin, alpha_buffer,
                          vc.factor, vc.step)
                    .enqueue(pair_range(vc.pairs, config_));
                KernelLaunch(runtime_, program_, "forward_sums")
                    .args(launch, vc.pair_runs, vc.cache.offsets, vc.pair_bin, vc.factor, vc.sums,
                          LocalMemory{page_padded(bins * sizeof(cl_ulong))})
                    .enqueue(item_range(vc.items));
            }
            q.enqueueReadBuffer(vc.sums, CL_FALSE, 0, (bins + 1) * sizeof(cl_ulong), sums[v].data());
        }
        q.finish();
    });
    forward_ms_ = ms_since(t0);
    ++forward_calls_;
    std::vector<ViewHistogram> out(caches_.size());
    for (std::size_t v = 0; v < caches_.size(); ++v) {
        ViewHistogram& h = out[v];
        const ViewCache& vc = caches_[v];
        h.view = vc.view;
        h.count = vc.counts;
        h.visibility_sum.resize(bins);
        for (std::size_t b = 0; b < bins; ++b) h.visibility_sum[b] = static_cast<double>(sums[v][b]) / vc.cache.fixed_scale;
        h.ray_opacity_sum = static_cast<double>(sums[v][bins]) / vc.cache.fixed_scale;
        finish_means(h);
    }
    return out;
}

std::vector<double> HistogramGradient::gradient_of_sums(const TfTable& tf,
                                                        const std::vector<std::vector<double>>& d_sum) {
    check_tf(tf);
    if (d_sum.size() != caches_.size()) throw Error("gradient: one dL/dS row per view expected");
    const std::size_t bins = static_cast<std::size_t>(settings_.bins);
    for (const auto& row : d_sum)
        if (row.size() != bins) throw Error("gradient: dL/dS has " + std::to_string(row.size()) + " bins, not " +
                                            std::to_string(bins));
    const std::vector<int>& class_entry = caches_.front().cache.class_entry;
    const std::size_t classes = class_entry.size();
    ClassTables tables = class_tables(tf, class_entry, settings_.step);
    std::vector<std::vector<double>> item_grads(caches_.size());
    const auto t0 = Clock::now();
    const cl::Buffer alpha_buffer = input_buffer(runtime_, tables.alpha, "gradient alpha");
    const cl::Buffer keep_buffer = input_buffer(runtime_, tables.keep, "gradient keep");
    const cl::Buffer log_buffer = input_buffer(runtime_, tables.log_keep, "gradient log keep");
    std::vector<cl::Buffer> weights;
    for (std::size_t v = 0; v < caches_.size(); ++v) weights.push_back(input_buffer(runtime_, d_sum[v], "dL/dS"));
    cl_call(runtime_, "backward_keep", [&] {
        auto& q = runtime_.queue();
        for (std::size_t v = 0; v < caches_.size(); ++v) {
            ViewCache& vc = caches_[v];
            const VhGradientLaunch launch = launch_of(vc, true);
            const std::size_t items = std::max<std::size_t>(1, vc.items);
            item_grads[v].resize(items * classes);
            if (vc.pairs == 0) {  // no runs: every derivative is 0
                std::fill(item_grads[v].begin(), item_grads[v].end(), 0.0);
                continue;
            }
            KernelLaunch(runtime_, program_, "pair_tables")
                .args(launch, vc.pair_key, alpha_buffer, keep_buffer, log_buffer, vc.pair_bin, weights[v], vc.factor,
                      vc.step)
                .enqueue(pair_range(vc.pairs, config_));
            KernelLaunch(runtime_, program_, "backward_keep")
                .args(launch, vc.pair_runs, vc.cache.offsets, vc.step, vc.pair_class, vc.scratch, vc.item_grad,
                      LocalMemory{page_padded(classes * sizeof(double))})
                .enqueue(item_range(vc.items));
            q.enqueueReadBuffer(vc.item_grad, CL_FALSE, 0, item_grads[v].size() * sizeof(double), item_grads[v].data());
        }
        q.finish();
    });
    gradient_ms_ = ms_since(t0);
    ++gradient_calls_;
    // Items in a fixed order (views, then items, then classes): the same bytes on every run.
    std::vector<double> d_keep(classes, 0.0);
    for (const auto& g : item_grads)
        for (std::size_t i = 0; i < g.size(); i += classes)
            for (std::size_t c = 0; c < classes; ++c) d_keep[c] += g[i + c];
    std::vector<double> d_alpha(static_cast<std::size_t>(tf.entries), 0.0);
    for (std::size_t c = 0; c < classes; ++c)
        d_alpha[class_entry[c]] += d_keep[c] * d_keep_d_alpha(tf.alpha[class_entry[c]], settings_.step);
    return d_alpha;
}

std::vector<double> HistogramGradient::gradient_of_means(const TfTable& tf,
                                                         const std::vector<std::vector<double>>& d_mean) {
    std::vector<std::vector<double>> d_sum = d_mean;
    for (std::size_t v = 0; v < d_sum.size() && v < caches_.size(); ++v)
        for (std::size_t b = 0; b < d_sum[v].size() && b < caches_[v].counts.size(); ++b)
            d_sum[v][b] = caches_[v].counts[b] ? d_mean[v][b] / static_cast<double>(caches_[v].counts[b]) : 0.0;
    return gradient_of_sums(tf, d_sum);
}

HostRuns HistogramGradient::host_runs(std::size_t view) {
    const ViewCache& vc = caches_.at(view);
    HostRuns h;
    h.runs.resize(vc.cache.runs_total);
    h.offsets.resize(vc.cache.rays + 1);
    cl_call(runtime_, "clEnqueueReadBuffer(run cache)", [&] {
        auto& q = runtime_.queue();
        if (!h.runs.empty())
            q.enqueueReadBuffer(vc.cache.runs, CL_FALSE, 0, h.runs.size() * sizeof(cl_uint), h.runs.data());
        q.enqueueReadBuffer(vc.cache.offsets, CL_TRUE, 0, h.offsets.size() * sizeof(cl_ulong), h.offsets.data());
    });
    h.class_bin = vc.cache.class_bin_host;
    h.class_entry = vc.cache.class_entry;
    h.counts = vc.counts;
    h.fixed_scale = vc.cache.fixed_scale;
    h.bins = settings_.bins;
    return h;
}

}  // namespace vh

// Host side of kernels/gradient.cl: per-view run caches held for one optimisation, forward sums and adjoint launches.
#include "render/gradient.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "cl/cl_error.hpp"
#include "cl/kernel_launch.hpp"
#include "core/error.hpp"
#include "render/cpu_reference.hpp"

namespace vh {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
// The launch constants of one view's cache; fixed_scale is 2^s, exact in float.
VhGradientLaunch gradient_launch(const HistogramEngine::RunCacheBuffers& cache, int bins, std::uint64_t scratch_stride) {
    return {static_cast<vh_int>(cache.rays), static_cast<vh_int>(bins), static_cast<vh_int>(cache.classes),
            static_cast<vh_float>(cache.fixed_scale), static_cast<vh_int>(scratch_stride)};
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
                                     const std::vector<View>& views)
    : runtime_(engine.runtime()), config_(engine.config()), settings_(settings) {
    if (views.empty()) throw UsageError("the gradient needs at least one view");
    if (!engine.run_cache_applies({}, settings))
        throw UsageError("the gradient method needs the run cache: a device with fp64, --ert 0 and bins + entries < 65536");
    program_ = runtime_.program("gradient.cl", gradient_build_options(config_));
    const auto& ctx = runtime_.context();
    for (const View& view : views) {
        ViewCache vc;
        vc.view = view;
        vc.cache = engine.run_cache_buffers(settings, view);
        vc.counts = vc.cache.counts;
        vc.items = population_range(config_, vc.cache.rays).global[0];
        // backward_keep keeps T_r of one ray at a time per work-item: the longest ray's runs (offsets read once).
        std::vector<std::uint64_t> offsets(vc.cache.rays + 1);
        cl_call(runtime_, "clEnqueueReadBuffer(run offsets)", [&] {
            runtime_.queue().enqueueReadBuffer(vc.cache.offsets, CL_TRUE, 0, offsets.size() * sizeof(cl_ulong),
                                               offsets.data());
        });
        for (std::size_t r = 0; r + 1 < offsets.size(); ++r)
            vc.scratch_stride = std::max(vc.scratch_stride, offsets[r + 1] - offsets[r]);
        vc.scratch_stride = std::max<std::uint64_t>(1, vc.scratch_stride);
        if (vc.scratch_stride > static_cast<std::uint64_t>(std::numeric_limits<vh_int>::max()))
            throw Error("gradient: a ray of " + std::to_string(vc.scratch_stride) + " runs is too long");
        cl_call(runtime_, "clCreateBuffer(gradient scratch)", [&] {
            vc.scratch = cl::Buffer(ctx, CL_MEM_READ_WRITE,
                                    std::max<std::size_t>(1, vc.items) * vc.scratch_stride * sizeof(double));
            vc.item_grad = cl::Buffer(ctx, CL_MEM_READ_WRITE,
                                      std::max<std::size_t>(1, vc.items) * vc.cache.classes * sizeof(double));
            vc.sums = cl::Buffer(ctx, CL_MEM_READ_WRITE, settings.bins * sizeof(cl_ulong));
            vc.opacity = cl::Buffer(ctx, CL_MEM_READ_WRITE, sizeof(cl_ulong));
        });
        caches_.push_back(std::move(vc));
    }
}

std::vector<ViewHistogram> HistogramGradient::evaluate(const TfTable& tf) {
    validate(tf, "transfer function");
    if (tf.rows != 1 || tf.entries != settings_.tf_entries)
        throw UsageError("the gradient path takes a one-row TF of " + std::to_string(settings_.tf_entries) + " entries");
    const std::size_t bins = static_cast<std::size_t>(settings_.bins);
    ClassTables tables = class_tables(tf, caches_.front().cache.class_entry, settings_.step);
    std::vector<std::vector<cl_ulong>> sums(caches_.size(), std::vector<cl_ulong>(bins));
    std::vector<cl_ulong> opacity(caches_.size());
    const auto t0 = Clock::now();
    cl_call(runtime_, "forward_sums", [&] {
        const auto& ctx = runtime_.context();
        auto& q = runtime_.queue();
        auto table = [&](std::vector<double>& v) {
            return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(double), v.data());
        };
        cl::Buffer alpha_buffer = table(tables.alpha), keep_buffer = table(tables.keep),
                   log_buffer = table(tables.log_keep);
        // All views enqueued before one wait: the device works through them back to back.
        for (std::size_t v = 0; v < caches_.size(); ++v) {
            ViewCache& vc = caches_[v];
            q.enqueueFillBuffer(vc.sums, cl_ulong{0}, 0, bins * sizeof(cl_ulong));
            q.enqueueFillBuffer(vc.opacity, cl_ulong{0}, 0, sizeof(cl_ulong));
            KernelLaunch(runtime_, program_, "forward_sums")
                .args(gradient_launch(vc.cache, static_cast<int>(bins), vc.scratch_stride), vc.cache.runs,
                      vc.cache.offsets, alpha_buffer, keep_buffer, log_buffer, vc.cache.class_bin, vc.sums, vc.opacity,
                      LocalMemory{page_padded(bins * sizeof(cl_ulong))})
                .run(item_range(vc.items));
            q.enqueueReadBuffer(vc.sums, CL_FALSE, 0, bins * sizeof(cl_ulong), sums[v].data());
            q.enqueueReadBuffer(vc.opacity, CL_FALSE, 0, sizeof(cl_ulong), &opacity[v]);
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
        h.ray_opacity_sum = static_cast<double>(opacity[v]) / vc.cache.fixed_scale;
        finish_means(h);
    }
    return out;
}

std::vector<double> HistogramGradient::gradient_of_sums(const TfTable& tf,
                                                        const std::vector<std::vector<double>>& d_sum) {
    validate(tf, "transfer function");
    if (tf.rows != 1 || tf.entries != settings_.tf_entries)
        throw UsageError("the gradient path takes a one-row TF of " + std::to_string(settings_.tf_entries) + " entries");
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
    cl_call(runtime_, "backward_keep", [&] {
        const auto& ctx = runtime_.context();
        auto& q = runtime_.queue();
        auto table = [&](const std::vector<double>& v) {
            return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(double),
                              const_cast<double*>(v.data()));
        };
        cl::Buffer alpha_buffer = table(tables.alpha), keep_buffer = table(tables.keep),
                   log_buffer = table(tables.log_keep);
        std::vector<cl::Buffer> weights;
        for (std::size_t v = 0; v < caches_.size(); ++v) {
            ViewCache& vc = caches_[v];
            weights.push_back(table(d_sum[v]));
            KernelLaunch(runtime_, program_, "backward_keep")
                .args(gradient_launch(vc.cache, static_cast<int>(bins), vc.scratch_stride), vc.cache.runs,
                      vc.cache.offsets, alpha_buffer, keep_buffer, log_buffer, vc.cache.class_bin, weights.back(),
                      vc.scratch, vc.item_grad,
                      LocalMemory{page_padded(classes * sizeof(double))})
                .run(item_range(vc.items));
            const std::size_t items = std::max<std::size_t>(1, vc.items);
            item_grads[v].resize(items * classes);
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

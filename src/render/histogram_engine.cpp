// OpenCL path of the visibility histogram: per-view geometry in double on the host, one launch for all views.
#include "render/histogram_engine.hpp"

#include <bit>
#include <chrono>
#include <cmath>

#include "cl/cl_error.hpp"
#include "common/error.hpp"
#include "render/cpu_reference.hpp"
#include "render/view_geometry.hpp"
#include "render/kernel_view.hpp"
#include "vh_types.h"

namespace vh {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Local buffers rounded up to whole 4 KiB pages: on CPU devices the local histograms of work-groups running on
// different cores would otherwise share cache lines, and every flush would bounce them between the cores.
std::size_t padded_local_bytes(std::size_t bytes) { return (bytes + 4095) / 4096 * 4096; }

}  // namespace

std::vector<double> corrected_tf_pairs(const TfTable& tf, double step_ratio) {
    std::vector<double> pairs(tf.alpha.size() * 2);
    for (std::size_t i = 0; i < tf.alpha.size(); ++i) {
        const double a = corrected_opacity(tf.alpha[i], step_ratio);
        pairs[2 * i] = a;
        // 1 - a, exactly (1-alpha)^ratio: computed directly so it keeps its relative precision near a = 1.
        pairs[2 * i + 1] = tf.alpha[i] >= 1.0 ? 0.0 : std::exp(step_ratio * std::log1p(-tf.alpha[i]));
    }
    return pairs;
}

HistogramEngine::HistogramEngine(ClRuntime& runtime, const Volume& volume, std::optional<KernelConfig> config)
    : runtime_(runtime), volume_(volume), config_(config ? *config : default_kernel_config(runtime.info().type)),
      min_max_(volume.min_max()) {
    if (!runtime_.info().fp64) config_.double_accumulation = false;
    const auto t0 = Clock::now();
    cl_call(runtime_, "clCreateBuffer(volume)", [&] {
        volume_buffer_ = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, volume_.data.size(),
                                    const_cast<std::byte*>(volume_.data.data()));
    });
    timing_.upload_ms = ms_since(t0);
}

std::pair<double, double> HistogramEngine::value_range(const HistogramSettings& settings) const {
    return settings.range ? *settings.range : min_max_;
}

std::vector<ViewHistogram> HistogramEngine::compute(const TfTable& tf, const HistogramSettings& settings,
                                                    const std::vector<View>& views) {
    validate(settings);
    validate(tf, "transfer function");
    if (tf.entries != settings.tf_entries)
        throw UsageError("TF table has " + std::to_string(tf.entries) + " entries, settings ask for " +
                         std::to_string(settings.tf_entries));
    if (views.empty()) return {};
    // Geometry: W, H, K are the same for every view (they depend on |E| only).
    std::vector<VhView> view_params(views.size());
    ViewGeometry g0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        const ViewGeometry g = make_view_geometry(volume_, views[i], settings.step, settings.ray_spacing);
        if (i == 0) g0 = g;
        view_params[i] = kernel_view(g, volume_, static_cast<int>(i));
    }
    const double fixed_scale = std::ldexp(1.0, fixed_bits_for(g0));
    VhLaunch launch = launch_for(g0, settings, fixed_scale);
    launch.tf_rows = tf.rows;
    launch.tf_row_kind = tf.row_kind == TfRows::Single ? VH_TF_SINGLE
                         : tf.row_kind == TfRows::PerSlice ? VH_TF_PER_SLICE : VH_TF_PER_VIEW;

    const auto t_upload = Clock::now();
    const std::vector<double> pairs_double = corrected_tf_pairs(tf, settings.step);
    const std::vector<float> pairs_float(pairs_double.begin(), pairs_double.end());
    const void* pairs = config_.double_accumulation ? static_cast<const void*>(pairs_double.data())
                                                    : static_cast<const void*>(pairs_float.data());
    const std::size_t pairs_bytes = pairs_double.size() * (config_.double_accumulation ? sizeof(double) : sizeof(float));
    const std::size_t nviews = views.size(), bins = static_cast<std::size_t>(settings.bins);
    const std::vector<cl_ushort> class_table = value_class_table(settings);
    cl::Buffer tf_buffer, class_buffer, views_buffer, sum_buffer, count_buffer, extra_buffer;
    cl_call(runtime_, "clCreateBuffer(histogram inputs/outputs)", [&] {
        tf_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, pairs_bytes,
                               const_cast<void*>(pairs));
        views_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                  view_params.size() * sizeof(VhView), view_params.data());
        class_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                  class_table.size() * sizeof(cl_ushort), const_cast<cl_ushort*>(class_table.data()));
        sum_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_WRITE, nviews * bins * sizeof(cl_ulong));
        count_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_WRITE, nviews * bins * sizeof(cl_ulong));
        extra_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_WRITE, nviews * VH_EXTRA_COUNT * sizeof(cl_ulong));
        const cl_ulong zero = 0;
        auto& q = runtime_.queue();
        q.enqueueFillBuffer(sum_buffer, zero, 0, nviews * bins * sizeof(cl_ulong));
        q.enqueueFillBuffer(count_buffer, zero, 0, nviews * bins * sizeof(cl_ulong));
        q.enqueueFillBuffer(extra_buffer, zero, 0, nviews * VH_EXTRA_COUNT * sizeof(cl_ulong));
    });
    timing_.upload_ms = ms_since(t_upload);

    cl::Program program = runtime_.program(
        "visibility.cl", visibility_build_options(volume_, settings.interpolation, config_));
    const auto t_kernel = Clock::now();
    cl_call(runtime_, "clEnqueueNDRangeKernel(visibility_histogram)", [&] {
        cl::Kernel kernel(program, "visibility_histogram");
        int arg = 0;
        kernel.setArg(arg++, volume_buffer_);
        kernel.setArg(arg++, tf_buffer);
        kernel.setArg(arg++, class_buffer);
        kernel.setArg(arg++, views_buffer);
        kernel.setArg(arg++, sizeof(VhLaunch), &launch);
        kernel.setArg(arg++, sum_buffer);
        kernel.setArg(arg++, count_buffer);
        kernel.setArg(arg++, extra_buffer);
        kernel.setArg(arg++, cl::Local(padded_local_bytes(bins * sizeof(cl_ulong))));
        kernel.setArg(arg++, cl::Local(padded_local_bytes(bins * sizeof(cl_uint))));
        kernel.setArg(arg++, cl::Local(padded_local_bytes(VH_EXTRA_COUNT * sizeof(cl_ulong))));
        const cl::NDRange global = tile_items(g0, nviews);
        const cl::NDRange local(config_.group_width, config_.group_height, 1);
        runtime_.queue().enqueueNDRangeKernel(kernel, cl::NullRange, global, local);
        runtime_.queue().finish();
    });
    timing_.kernel_ms = ms_since(t_kernel);

    const auto t_read = Clock::now();
    std::vector<cl_ulong> sums(nviews * bins), counts(nviews * bins), extras(nviews * VH_EXTRA_COUNT);
    cl_call(runtime_, "clEnqueueReadBuffer(histograms)", [&] {
        auto& q = runtime_.queue();
        q.enqueueReadBuffer(sum_buffer, CL_FALSE, 0, sums.size() * sizeof(cl_ulong), sums.data());
        q.enqueueReadBuffer(count_buffer, CL_FALSE, 0, counts.size() * sizeof(cl_ulong), counts.data());
        q.enqueueReadBuffer(extra_buffer, CL_TRUE, 0, extras.size() * sizeof(cl_ulong), extras.data());
    });
    timing_.readback_ms = ms_since(t_read);

    std::vector<ViewHistogram> out(nviews);
    evaluations_ += nviews;
    timing_.samples = 0;
    for (std::size_t v = 0; v < nviews; ++v) {
        ViewHistogram& h = out[v];
        h.view = views[v];
        h.visibility_sum.resize(bins);
        h.count.resize(bins);
        for (std::size_t b = 0; b < bins; ++b) {
            h.visibility_sum[b] = static_cast<double>(sums[v * bins + b]) / fixed_scale;
            h.count[b] = counts[v * bins + b];
            timing_.samples += h.count[b];
        }
        h.ray_opacity_sum = static_cast<double>(extras[v * VH_EXTRA_COUNT + VH_EXTRA_OPACITY]) / fixed_scale;
        h.terminated_rays = extras[v * VH_EXTRA_COUNT + VH_EXTRA_TERMINATED];
        h.ert_bound = settings.ert * static_cast<double>(h.terminated_rays);
        finish_means(h);
    }
    return out;
}

double HistogramEngine::sample_only_ms(const HistogramSettings& settings, const View& view) {
    const ViewGeometry g = make_view_geometry(volume_, view, settings.step, settings.ray_spacing);
    VhView vp = kernel_view(g, volume_, 0);
    const VhLaunch launch = launch_for(g, settings, 1.0);
    cl::Program program = runtime_.program(
        "visibility.cl", visibility_build_options(volume_, settings.interpolation, config_));
    const cl::NDRange items = tile_items(g, 1);
    double ms = 0.0;
    cl_call(runtime_, "sample_only", [&] {
        cl::Buffer view_buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(VhView), &vp);
        cl::Buffer out(runtime_.context(), CL_MEM_WRITE_ONLY, sizeof(float) * items[0] * items[1]);
        cl::Kernel kernel(program, "sample_only");
        kernel.setArg(0, volume_buffer_);
        kernel.setArg(1, view_buffer);
        kernel.setArg(2, sizeof(VhLaunch), &launch);
        kernel.setArg(3, out);
        const auto t0 = Clock::now();
        runtime_.queue().enqueueNDRangeKernel(kernel, cl::NullRange, items,
                                              cl::NDRange(config_.group_width, config_.group_height, 1));
        runtime_.queue().finish();
        ms = ms_since(t0);
    });
    return ms;
}

std::vector<cl_ushort> HistogramEngine::value_class_table(const HistogramSettings& settings) const {
    if (!uses_class_table(volume_.type, settings.interpolation, config_)) return {0, 0};  // unused placeholder
    // (entry, bin) of every voxel value, as the reference classifies them: floor((v - lo) N / (hi - lo)) in double,
    // which is exact for integer v (the quotient of integers is never within an ulp of an integer it is not).
    const auto [lo, hi] = value_range(settings);
    const int first = volume_.type == VoxelType::Int16 ? -32768 : 0;
    const int count = volume_.type == VoxelType::UInt8 ? 256 : 65536;
    std::vector<cl_ushort> table(2 * static_cast<std::size_t>(count));
    auto cell = [&](double v, int cells) {
        if (!(hi > lo)) return 0;
        return std::clamp(static_cast<int>(std::floor((v - lo) * cells / (hi - lo))), 0, cells - 1);
    };
    for (int i = 0; i < count; ++i) {
        table[2 * i] = static_cast<cl_ushort>(cell(first + i, settings.tf_entries));
        table[2 * i + 1] = static_cast<cl_ushort>(cell(first + i, settings.bins));
    }
    return table;
}

cl::NDRange HistogramEngine::tile_items(const ViewGeometry& g, std::size_t views) const {
    // One work-item per tile of rays, padded to whole work-groups.
    const int items_a = (g.width + config_.tile_width - 1) / config_.tile_width;
    const int items_b = (g.height + config_.tile_height - 1) / config_.tile_height;
    return cl::NDRange(round_up(items_a, config_.group_width), round_up(items_b, config_.group_height), views);
}

int HistogramEngine::fixed_bits_for(const ViewGeometry& g) const {
    // A view's total visibility is at most its number of rays: keep the sum below 2^62.
    const double rays = static_cast<double>(g.width) * g.height;
    return std::min(config_.max_fixed_bits, 62 - static_cast<int>(std::ceil(std::log2(rays + 1.0))) - 1);
}

VhLaunch HistogramEngine::launch_for(const ViewGeometry& g, const HistogramSettings& settings,
                                     double fixed_scale) const {
    const auto [lo, hi] = value_range(settings);
    VhLaunch launch{};
    for (int a = 0; a < 3; ++a) launch.dims[a] = static_cast<vh_int>(volume_.dims[a]);
    launch.value_lo = static_cast<float>(lo);
    launch.value_span = static_cast<float>(hi - lo);
    launch.ert = static_cast<float>(settings.ert);
    launch.fixed_scale = static_cast<float>(fixed_scale);
    launch.width = g.width;
    launch.height = g.height;
    launch.samples = g.samples_per_ray;
    launch.bins = settings.bins;
    launch.entries = settings.tf_entries;
    launch.tf_rows = 1;
    launch.tf_row_kind = VH_TF_SINGLE;
    launch.bin_shift = -1;
    if (settings.tf_entries % settings.bins == 0) {
        const int ratio = settings.tf_entries / settings.bins;
        if ((ratio & (ratio - 1)) == 0) launch.bin_shift = std::countr_zero(static_cast<unsigned>(ratio));
    }
    return launch;
}

// The runs of every ray of one view for one set of TF-independent settings.
struct HistogramEngine::RunCache {
    View view;
    HistogramSettings settings;
    std::pair<double, double> range;
    ViewGeometry geometry;
    double fixed_scale = 1.0;
    int classes = 0;
    std::vector<int> class_bin, class_entry;
    cl::Buffer runs, offsets, class_bin_buffer;
    std::vector<std::uint64_t> counts;
    RunCacheInfo info;

    bool matches(const HistogramSettings& s, const View& v, std::pair<double, double> r) const {
        return v.yaw == view.yaw && v.pitch == view.pitch && s.bins == settings.bins &&
               s.tf_entries == settings.tf_entries && s.step == settings.step && s.ray_spacing == settings.ray_spacing &&
               s.interpolation == settings.interpolation && r == range;
    }
};

namespace {
constexpr std::size_t kLanes = 8;         // VH_LANES in population.cl
constexpr std::size_t kMaxChunks = 16;    // VH_MAX_CHUNKS
constexpr int kRaysPerItem = 256;         // VH_RAYS_PER_ITEM
constexpr std::uint64_t kMaxRunBytes = std::uint64_t{1} << 30;
}  // namespace

std::optional<HistogramEngine::RunCacheInfo> HistogramEngine::run_cache_info() const {
    if (!run_cache_) return std::nullopt;
    return run_cache_->info;
}

bool HistogramEngine::run_cache_applies(const std::vector<TfTable>& tfs, const HistogramSettings& settings) const {
    if (!runtime_.info().fp64 || settings.ert > 0.0) return false;  // runs cannot stop part-way at T < ert
    if (settings.tf_entries + settings.bins >= 65536) return false;   // class ids are 16 bits
    for (const TfTable& tf : tfs)
        if (tf.rows != 1 || tf.entries != settings.tf_entries) return false;
    return static_cast<std::uint64_t>(settings.bins) * kLanes * sizeof(cl_ulong) <= runtime_.info().local_memory / 2;
}

HistogramEngine::RunCacheBuffers HistogramEngine::run_cache_buffers(const HistogramSettings& settings,
                                                                   const View& view) {
    validate(settings);
    if (!run_cache_ || !run_cache_->matches(settings, view, value_range(settings))) build_run_cache(settings, view);
    const RunCache& c = *run_cache_;
    return {c.runs, c.offsets, c.class_bin_buffer, c.class_bin, c.class_entry, c.counts,
            c.info.rays, c.info.runs, c.classes, c.fixed_scale};
}

void HistogramEngine::build_run_cache(const HistogramSettings& settings, const View& view) {
    const auto t0 = Clock::now();
    auto cache = std::make_shared<RunCache>();
    cache->view = view;
    cache->settings = settings;
    cache->range = value_range(settings);
    cache->geometry = make_view_geometry(volume_, view, settings.step, settings.ray_spacing);
    const ViewGeometry& g = cache->geometry;
    cache->fixed_scale = std::ldexp(1.0, fixed_bits_for(g));

    // Classes: cells of the merged partition of [0,1] by entries and bins (exact integer arithmetic).
    const std::int64_t n = settings.tf_entries, b = settings.bins;
    std::vector<int> class_base(n), bin_low(n), bin_high(n);
    for (std::int64_t e = 0; e < n; ++e) {
        bin_low[e] = static_cast<int>(e * b / n);
        bin_high[e] = static_cast<int>(((e + 1) * b + n - 1) / n - 1);
        class_base[e] = cache->classes;
        for (int bin = bin_low[e]; bin <= bin_high[e]; ++bin) {
            cache->class_bin.push_back(bin);
            cache->class_entry.push_back(static_cast<int>(e));
        }
        cache->classes += bin_high[e] - bin_low[e] + 1;
    }

    VhView vp = kernel_view(g, volume_, 0);
    const VhLaunch launch = launch_for(g, settings, cache->fixed_scale);
    const std::size_t rays = static_cast<std::size_t>(g.width) * g.height;
    cl::Program program = runtime_.program(
        "population.cl", sampling_build_options(volume_, settings.interpolation, true));
    const auto& ctx = runtime_.context();
    auto& q = runtime_.queue();
    cl_call(runtime_, "build_runs", [&] {
        cl::Buffer view_buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(VhView), &vp);
        auto int_buffer = [&](std::vector<int>& v) {
            return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(int), v.data());
        };
        cl::Buffer base_buffer = int_buffer(class_base), low_buffer = int_buffer(bin_low),
                   high_buffer = int_buffer(bin_high);
        cache->class_bin_buffer = int_buffer(cache->class_bin);
        cl::Buffer totals(ctx, CL_MEM_READ_WRITE, rays * sizeof(cl_uint));
        cl::Buffer count_buffer(ctx, CL_MEM_READ_WRITE, settings.bins * sizeof(cl_ulong));
        q.enqueueFillBuffer(count_buffer, cl_ulong{0}, 0, settings.bins * sizeof(cl_ulong));
        cl::Kernel kernel(program, "build_runs");
        kernel.setArg(0, volume_buffer_);
        kernel.setArg(1, view_buffer);
        kernel.setArg(2, sizeof(VhLaunch), &launch);
        kernel.setArg(3, base_buffer);
        kernel.setArg(4, low_buffer);
        kernel.setArg(5, high_buffer);
        kernel.setArg(6, cache->class_bin_buffer);
        kernel.setArg(7, totals);
        kernel.setArg(8, sizeof(cl_mem), nullptr);  // offsets unused in pass 1
        kernel.setArg(9, sizeof(cl_mem), nullptr);  // runs == 0 selects pass 1
        kernel.setArg(10, count_buffer);
        kernel.setArg(11, cl::Local(padded_local_bytes(settings.bins * sizeof(cl_uint))));
        const cl::NDRange global((g.width + 7) / 8, (g.height + 7) / 8);
        q.enqueueNDRangeKernel(kernel, cl::NullRange, global, cl::NDRange(1, 1));
        std::vector<cl_uint> per_ray(rays);
        q.enqueueReadBuffer(totals, CL_TRUE, 0, rays * sizeof(cl_uint), per_ray.data());
        cache->counts.resize(settings.bins);
        q.enqueueReadBuffer(count_buffer, CL_TRUE, 0, settings.bins * sizeof(cl_ulong), cache->counts.data());
        std::vector<cl_ulong> offsets(rays + 1, 0);
        for (std::size_t r = 0; r < rays; ++r) offsets[r + 1] = offsets[r] + per_ray[r];
        cache->info.runs = offsets[rays];
        if (cache->info.runs * sizeof(cl_uint) > kMaxRunBytes)
            throw Error("the run cache of this view would need " + std::to_string(cache->info.runs * 4 >> 20) + " MiB");
        cache->offsets = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, offsets.size() * sizeof(cl_ulong),
                                    offsets.data());
        cache->runs = cl::Buffer(ctx, CL_MEM_READ_WRITE, std::max<std::uint64_t>(1, cache->info.runs) * sizeof(cl_uint));
        kernel.setArg(8, cache->offsets);
        kernel.setArg(9, cache->runs);
        q.enqueueNDRangeKernel(kernel, cl::NullRange, global, cl::NDRange(1, 1));
        q.finish();
    });
    cache->info.rays = rays;
    cache->info.classes = cache->classes;
    for (auto c : cache->counts) cache->info.samples += c;
    cache->info.build_ms = ms_since(t0);
    run_cache_ = std::move(cache);
}

std::vector<ViewHistogram> HistogramEngine::evaluate_runs(const std::vector<TfTable>& tfs,
                                                          const HistogramSettings& settings, const View& view,
                                                          std::size_t first, std::size_t count) {
    const RunCache& cache = *run_cache_;
    const std::size_t lanes = (count + kLanes - 1) / kLanes * kLanes;
    const std::size_t classes = static_cast<std::size_t>(cache.classes), bins = static_cast<std::size_t>(settings.bins);
    std::vector<double> alpha(classes * lanes, 0.0), keep(classes * lanes, 1.0), log_keep(classes * lanes, 0.0);
    for (std::size_t p = 0; p < count; ++p) {
        const TfTable& tf = tfs[first + p];
        for (std::size_t c = 0; c < classes; ++c) {
            const double a = tf.alpha[cache.class_entry[c]];
            const double log_through = a >= 1.0 ? -INFINITY : settings.step * std::log1p(-a);
            alpha[c * lanes + p] = corrected_opacity(a, settings.step);
            keep[c * lanes + p] = std::exp(log_through);
            log_keep[c * lanes + p] = log_through;
        }
    }
    std::vector<cl_ulong> sums(bins * lanes), opacity(lanes);
    const auto t_kernel = Clock::now();
    cl::Program program = runtime_.program(
        "population.cl", sampling_build_options(volume_, settings.interpolation, true));
    cl_call(runtime_, "evaluate_population", [&] {
        const auto& ctx = runtime_.context();
        auto& q = runtime_.queue();
        auto table = [&](std::vector<double>& v) {
            return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(double), v.data());
        };
        cl::Buffer alpha_buffer = table(alpha), keep_buffer = table(keep), log_buffer = table(log_keep);
        cl::Buffer sum_buffer(ctx, CL_MEM_READ_WRITE, sums.size() * sizeof(cl_ulong));
        cl::Buffer opacity_buffer(ctx, CL_MEM_READ_WRITE, opacity.size() * sizeof(cl_ulong));
        q.enqueueFillBuffer(sum_buffer, cl_ulong{0}, 0, sums.size() * sizeof(cl_ulong));
        q.enqueueFillBuffer(opacity_buffer, cl_ulong{0}, 0, opacity.size() * sizeof(cl_ulong));
        cl::Kernel kernel(program, "evaluate_population");
        int arg = 0;
        kernel.setArg(arg++, cache.runs);
        kernel.setArg(arg++, cache.offsets);
        kernel.setArg(arg++, static_cast<cl_int>(cache.info.rays));
        kernel.setArg(arg++, alpha_buffer);
        kernel.setArg(arg++, keep_buffer);
        kernel.setArg(arg++, log_buffer);
        kernel.setArg(arg++, cache.class_bin_buffer);
        kernel.setArg(arg++, static_cast<cl_int>(lanes));
        kernel.setArg(arg++, static_cast<cl_int>(bins));
        kernel.setArg(arg++, cache.fixed_scale);
        kernel.setArg(arg++, sum_buffer);
        kernel.setArg(arg++, opacity_buffer);
        kernel.setArg(arg++, cl::Local(padded_local_bytes(bins * lanes * sizeof(cl_ulong))));
        kernel.setArg(arg++, cl::Local(padded_local_bytes(lanes * sizeof(cl_ulong))));
        const std::size_t items = (cache.info.rays + kRaysPerItem - 1) / kRaysPerItem;
        q.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(items), cl::NDRange(1));
        q.enqueueReadBuffer(sum_buffer, CL_FALSE, 0, sums.size() * sizeof(cl_ulong), sums.data());
        q.enqueueReadBuffer(opacity_buffer, CL_TRUE, 0, opacity.size() * sizeof(cl_ulong), opacity.data());
    });
    timing_.kernel_ms = ms_since(t_kernel);
    timing_.samples = cache.info.samples * count;
    std::vector<ViewHistogram> out(count);
    for (std::size_t p = 0; p < count; ++p) {
        ViewHistogram& h = out[p];
        h.view = view;
        h.count = cache.counts;
        h.visibility_sum.resize(bins);
        for (std::size_t b = 0; b < bins; ++b) h.visibility_sum[b] = static_cast<double>(sums[b * lanes + p]) / cache.fixed_scale;
        h.ray_opacity_sum = static_cast<double>(opacity[p]) / cache.fixed_scale;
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
    if (!run_cache_ || !run_cache_->matches(settings, view, value_range(settings))) build_run_cache(settings, view);
    const std::size_t local_budget = runtime_.info().local_memory / 2;
    std::size_t per_launch = std::min(kMaxChunks * kLanes,
                                      local_budget / (static_cast<std::size_t>(settings.bins) * sizeof(cl_ulong)) /
                                          kLanes * kLanes);
    per_launch = std::max(per_launch, kLanes);
    for (std::size_t first = 0; first < tfs.size(); first += per_launch) {
        auto part = evaluate_runs(tfs, settings, view, first, std::min(per_launch, tfs.size() - first));
        for (auto& h : part) out.push_back(std::move(h));
    }
    return out;
}

// Several views' run caches in one set of buffers: runs and offsets concatenated view after view.
struct HistogramEngine::MultiViewCache {
    std::vector<View> views;
    HistogramSettings settings;
    std::pair<double, double> range;
    std::vector<std::shared_ptr<RunCache>> caches;  // one per view (counts, classes, fixed scale)
    std::vector<cl_int> first_ray, first_item;        // V + 1 each
    std::vector<double> fixed_scale;                 // V
    cl::Buffer runs, offsets, first_ray_buffer, first_item_buffer, fixed_scale_buffer;

    bool matches(const HistogramSettings& s, const std::vector<View>& v, std::pair<double, double> r) const {
        if (v.size() != views.size() || caches.empty()) return false;
        for (std::size_t i = 0; i < v.size(); ++i)
            if (!caches[i]->matches(s, v[i], r)) return false;
        return true;
    }
};

void HistogramEngine::build_multi_view_cache(const HistogramSettings& settings, const std::vector<View>& views) {
    auto mv = std::make_shared<MultiViewCache>();
    mv->views = views;
    mv->settings = settings;
    mv->range = value_range(settings);
    std::uint64_t total_runs = 0, total_rays = 0;
    for (const View& v : views) {
        build_run_cache(settings, v);
        mv->caches.push_back(run_cache_);
        total_runs += run_cache_->info.runs;
        total_rays += run_cache_->info.rays;
    }
    if (total_runs * sizeof(cl_uint) > kMaxRunBytes)
        throw Error("the run caches of these " + std::to_string(views.size()) + " views would need " +
                    std::to_string(total_runs * 4 >> 20) + " MiB");
    if (total_rays >= (std::uint64_t{1} << 31)) throw Error("too many rays over the views for one launch");
    const auto& ctx = runtime_.context();
    auto& q = runtime_.queue();
    cl_call(runtime_, "concatenate run caches", [&] {
        std::vector<cl_ulong> offsets(total_rays + 1, 0);
        mv->runs = cl::Buffer(ctx, CL_MEM_READ_ONLY, std::max<std::uint64_t>(1, total_runs) * sizeof(cl_uint));
        std::uint64_t run_base = 0, ray_base = 0;
        int item_base = 0;
        for (const auto& c : mv->caches) {
            const std::uint64_t rays = c->info.rays;
            std::vector<cl_ulong> own(rays + 1);
            q.enqueueReadBuffer(c->offsets, CL_TRUE, 0, own.size() * sizeof(cl_ulong), own.data());
            for (std::uint64_t r = 0; r <= rays; ++r) offsets[ray_base + r] = run_base + own[r];
            if (c->info.runs > 0)
                q.enqueueCopyBuffer(c->runs, mv->runs, 0, run_base * sizeof(cl_uint), c->info.runs * sizeof(cl_uint));
            mv->first_ray.push_back(static_cast<cl_int>(ray_base));
            mv->first_item.push_back(item_base);
            mv->fixed_scale.push_back(c->fixed_scale);
            run_base += c->info.runs;
            ray_base += rays;
            item_base += static_cast<int>((rays + kRaysPerItem - 1) / kRaysPerItem);
        }
        mv->first_ray.push_back(static_cast<cl_int>(ray_base));
        mv->first_item.push_back(item_base);
        mv->offsets = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, offsets.size() * sizeof(cl_ulong),
                                 offsets.data());
        mv->first_ray_buffer = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                          mv->first_ray.size() * sizeof(cl_int), mv->first_ray.data());
        mv->first_item_buffer = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                           mv->first_item.size() * sizeof(cl_int), mv->first_item.data());
        mv->fixed_scale_buffer = cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                            mv->fixed_scale.size() * sizeof(double), mv->fixed_scale.data());
        q.finish();
    });
    multi_view_cache_ = std::move(mv);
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
    if (!multi_view_cache_ || !multi_view_cache_->matches(settings, views, value_range(settings)))
        build_multi_view_cache(settings, views);
    const MultiViewCache& mv = *multi_view_cache_;
    const RunCache& first = *mv.caches.front();
    const std::size_t nviews = views.size();
    const std::size_t classes = static_cast<std::size_t>(first.classes), bins = static_cast<std::size_t>(settings.bins);
    const std::size_t local_budget = runtime_.info().local_memory / 2;
    std::size_t per_launch =
        std::min(kMaxChunks * kLanes, local_budget / (bins * sizeof(cl_ulong)) / kLanes * kLanes);
    per_launch = std::max(per_launch, kLanes);
    cl::Program program = runtime_.program("population.cl", sampling_build_options(volume_, settings.interpolation, true));
    for (std::size_t start = 0; start < tfs.size(); start += per_launch) {
        const std::size_t count = std::min(per_launch, tfs.size() - start);
        const std::size_t lanes = (count + kLanes - 1) / kLanes * kLanes;
        // The same tables as evaluate_runs (classes do not depend on the view).
        std::vector<double> alpha(classes * lanes, 0.0), keep(classes * lanes, 1.0), log_keep(classes * lanes, 0.0);
        for (std::size_t p = 0; p < count; ++p) {
            const TfTable& tf = tfs[start + p];
            for (std::size_t c = 0; c < classes; ++c) {
                const double a = tf.alpha[first.class_entry[c]];
                const double log_through = a >= 1.0 ? -INFINITY : settings.step * std::log1p(-a);
                alpha[c * lanes + p] = corrected_opacity(a, settings.step);
                keep[c * lanes + p] = std::exp(log_through);
                log_keep[c * lanes + p] = log_through;
            }
        }
        std::vector<cl_ulong> sums(nviews * bins * lanes), opacity(nviews * lanes);
        const auto t_kernel = Clock::now();
        cl_call(runtime_, "evaluate_population_views", [&] {
            const auto& ctx = runtime_.context();
            auto& q = runtime_.queue();
            auto table = [&](std::vector<double>& v) {
                return cl::Buffer(ctx, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, v.size() * sizeof(double), v.data());
            };
            cl::Buffer alpha_buffer = table(alpha), keep_buffer = table(keep), log_buffer = table(log_keep);
            cl::Buffer sum_buffer(ctx, CL_MEM_READ_WRITE, sums.size() * sizeof(cl_ulong));
            cl::Buffer opacity_buffer(ctx, CL_MEM_READ_WRITE, opacity.size() * sizeof(cl_ulong));
            q.enqueueFillBuffer(sum_buffer, cl_ulong{0}, 0, sums.size() * sizeof(cl_ulong));
            q.enqueueFillBuffer(opacity_buffer, cl_ulong{0}, 0, opacity.size() * sizeof(cl_ulong));
            cl::Kernel kernel(program, "evaluate_population_views");
            int arg = 0;
            kernel.setArg(arg++, mv.runs);
            kernel.setArg(arg++, mv.offsets);
            kernel.setArg(arg++, mv.first_ray_buffer);
            kernel.setArg(arg++, mv.first_item_buffer);
            kernel.setArg(arg++, static_cast<cl_int>(nviews));
            kernel.setArg(arg++, mv.fixed_scale_buffer);
            kernel.setArg(arg++, alpha_buffer);
            kernel.setArg(arg++, keep_buffer);
            kernel.setArg(arg++, log_buffer);
            kernel.setArg(arg++, first.class_bin_buffer);
            kernel.setArg(arg++, static_cast<cl_int>(lanes));
            kernel.setArg(arg++, static_cast<cl_int>(bins));
            kernel.setArg(arg++, sum_buffer);
            kernel.setArg(arg++, opacity_buffer);
            kernel.setArg(arg++, cl::Local(padded_local_bytes(bins * lanes * sizeof(cl_ulong))));
            kernel.setArg(arg++, cl::Local(padded_local_bytes(lanes * sizeof(cl_ulong))));
            const std::size_t items = static_cast<std::size_t>(mv.first_item.back());
            if (items > 0) q.enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(items), cl::NDRange(1));
            q.enqueueReadBuffer(sum_buffer, CL_FALSE, 0, sums.size() * sizeof(cl_ulong), sums.data());
            q.enqueueReadBuffer(opacity_buffer, CL_TRUE, 0, opacity.size() * sizeof(cl_ulong), opacity.data());
        });
        timing_.kernel_ms = ms_since(t_kernel);
        timing_.samples = 0;
        for (std::size_t v = 0; v < nviews; ++v) {
            const RunCache& c = *mv.caches[v];
            timing_.samples += c.info.samples * count;
            for (std::size_t p = 0; p < count; ++p) {
                ViewHistogram h;
                h.view = views[v];
                h.count = c.counts;
                h.visibility_sum.resize(bins);
                const cl_ulong* s = sums.data() + v * bins * lanes;
                for (std::size_t b = 0; b < bins; ++b)
                    h.visibility_sum[b] = static_cast<double>(s[b * lanes + p]) / c.fixed_scale;
                h.ray_opacity_sum = static_cast<double>(opacity[v * lanes + p]) / c.fixed_scale;
                finish_means(h);
                out[start + p].push_back(std::move(h));
            }
        }
        evaluations_ += count * nviews;
    }
    return out;
}

}  // namespace vh

// OpenCL path of the visibility histogram: per-view geometry in double on the host, one launch for all views.
#include "render/histogram_engine.hpp"

#include <chrono>
#include <cmath>

#include "cl/cl_error.hpp"
#include "common/error.hpp"
#include "render/cpu_reference.hpp"
#include "render/view_geometry.hpp"
#include "vh_types.h"

namespace vh {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// A double as float hi + lo.
void split(const glm::dvec3& value, float hi[4], float lo[4]) {
    for (int a = 0; a < 3; ++a) {
        hi[a] = static_cast<float>(value[a]);
        lo[a] = static_cast<float>(value[a] - static_cast<double>(hi[a]));
    }
    hi[3] = lo[3] = 0.0f;
}
// World point/vector to continuous voxel coordinates (voxel centres at integers).
glm::dvec3 to_voxel_point(const glm::dvec3& p, const Volume& vol) {
    glm::dvec3 c;
    for (int a = 0; a < 3; ++a) c[a] = p[a] / vol.spacing[a] + vol.dims[a] / 2.0 - 0.5;
    return c;
}
glm::dvec3 to_voxel_vector(const glm::dvec3& v, const Volume& vol) {
    glm::dvec3 c;
    for (int a = 0; a < 3; ++a) c[a] = v[a] / vol.spacing[a];
    return c;
}

int round_up(int value, int multiple) { return (value + multiple - 1) / multiple * multiple; }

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
    const std::int64_t wide_limit = std::int64_t{1} << 31;
    const bool wide_index = volume_.voxel_count() >= wide_limit;

    // Geometry: W, H, K are the same for every view (they depend on |E| only).
    std::vector<VhView> view_params(views.size());
    ViewGeometry g0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        const ViewGeometry g = make_view_geometry(volume_, views[i], settings.step, settings.ray_spacing);
        if (i == 0) g0 = g;
        VhView& vp = view_params[i];
        split(to_voxel_point(g.ray_origin(0, 0), volume_), vp.origin, vp.origin_lo);
        split(to_voxel_vector(g.ray_spacing * g.axis_u, volume_), vp.axis_u, vp.axis_u_lo);
        split(to_voxel_vector(g.ray_spacing * g.axis_v, volume_), vp.axis_v, vp.axis_v_lo);
        split(to_voxel_vector(g.step * g.direction, volume_), vp.step, vp.step_lo);
        vp.view_index = static_cast<vh_int>(i);
        vp.pad[0] = vp.pad[1] = vp.pad[2] = 0;
    }
    const auto [lo, hi] = value_range(settings);
    const double rays = static_cast<double>(g0.width) * g0.height;
    const int fixed_bits = std::min(config_.max_fixed_bits, 62 - static_cast<int>(std::ceil(std::log2(rays + 1.0))) - 1);
    const double fixed_scale = std::ldexp(1.0, fixed_bits);

    VhLaunch launch{};
    for (int a = 0; a < 3; ++a) launch.dims[a] = static_cast<vh_int>(volume_.dims[a]);
    launch.value_lo = static_cast<float>(lo);
    launch.value_span = static_cast<float>(hi - lo);
    launch.ert = static_cast<float>(settings.ert);
    launch.fixed_scale = static_cast<float>(fixed_scale);
    launch.width = g0.width;
    launch.height = g0.height;
    launch.samples = g0.samples_per_ray;
    launch.bins = settings.bins;
    launch.entries = settings.tf_entries;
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
    cl::Buffer tf_buffer, views_buffer, sum_buffer, count_buffer, extra_buffer;
    cl_call(runtime_, "clCreateBuffer(histogram inputs/outputs)", [&] {
        tf_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, pairs_bytes,
                               const_cast<void*>(pairs));
        views_buffer = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                  view_params.size() * sizeof(VhView), view_params.data());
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
        "visibility.cl", visibility_build_options(volume_.type, settings.interpolation, config_, wide_index));
    const auto t_kernel = Clock::now();
    cl_call(runtime_, "clEnqueueNDRangeKernel(visibility_histogram)", [&] {
        cl::Kernel kernel(program, "visibility_histogram");
        int arg = 0;
        kernel.setArg(arg++, volume_buffer_);
        kernel.setArg(arg++, tf_buffer);
        kernel.setArg(arg++, views_buffer);
        kernel.setArg(arg++, sizeof(VhLaunch), &launch);
        kernel.setArg(arg++, sum_buffer);
        kernel.setArg(arg++, count_buffer);
        kernel.setArg(arg++, extra_buffer);
        kernel.setArg(arg++, cl::Local(bins * sizeof(cl_ulong)));
        kernel.setArg(arg++, cl::Local(bins * sizeof(cl_uint)));
        kernel.setArg(arg++, cl::Local(VH_EXTRA_COUNT * sizeof(cl_ulong)));
        const int items_a = (g0.width + config_.tile_width - 1) / config_.tile_width;
        const int items_b = (g0.height + config_.tile_height - 1) / config_.tile_height;
        const cl::NDRange global(round_up(items_a, config_.group_width), round_up(items_b, config_.group_height),
                                 nviews);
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

std::vector<ViewHistogram> HistogramEngine::compute_many(const std::vector<TfTable>& tfs,
                                                         const HistogramSettings& settings, const View& view) {
    std::vector<ViewHistogram> out;
    out.reserve(tfs.size());
    for (const TfTable& tf : tfs) out.push_back(compute(tf, settings, {view}).front());
    return out;
}

}  // namespace vh

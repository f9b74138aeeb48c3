// The slab_histogram launches of kernels/slab_visibility.cl: slabs uploaded one at a time, ray state carried between
// them (Carry) or restarted from the exclusive product of the slabs' transmittance images (TwoPass).
#include "render/slab_visibility.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "cl/device_memory.hpp"
#include "cl/kernel_launch.hpp"
#include "core/error.hpp"
#include "render/cpu_reference.hpp"
#include "render/device_volume.hpp"
#include "render/kernel_view.hpp"
#include "render/view_geometry.hpp"
#include "render/visibility.hpp"

namespace vh {

namespace {

constexpr std::size_t kStateReals = 6, kStateInts = 4;  // VH_SLAB_REALS, VH_SLAB_INTS of slab_visibility.cl

using Clock = std::chrono::steady_clock;

int tf_row_kind(TfRows rows) {
    return rows == TfRows::Single ? VH_TF_SINGLE : rows == TfRows::PerSlice ? VH_TF_PER_SLICE : VH_TF_PER_VIEW;
}

// Per-ray state of `rays` rays in the accumulation precision: T = 1 - opacity (incoming opacity `opacity[r]`, or 0),
// no open run, live.
template <typename Real>
std::vector<Real> fresh_reals(std::size_t rays, const std::vector<double>* transmittance,
                              const std::vector<double>* opacity) {
    std::vector<Real> out(rays * kStateReals, Real(0));
    for (std::size_t r = 0; r < rays; ++r) {
        out[r * kStateReals] = transmittance ? static_cast<Real>((*transmittance)[r]) : Real(1);
        out[r * kStateReals + 1] = opacity ? static_cast<Real>((*opacity)[r]) : Real(0);
    }
    return out;
}

std::vector<std::int32_t> fresh_ints(std::size_t rays) {
    std::vector<std::int32_t> out(rays * kStateInts, 0);
    for (std::size_t r = 0; r < rays; ++r) {
        out[r * kStateInts] = -1;     // no open run
        out[r * kStateInts + 2] = 1;  // live
    }
    return out;
}

cl::Buffer read_write_copy(ClRuntime& runtime, const void* data, std::size_t bytes, const char* what) {
    cl::Buffer buffer;
    const std::string call = std::string("clCreateBuffer(") + what + ")";
    cl_call(runtime, call.c_str(), [&] {
        buffer = cl::Buffer(runtime.context(), CL_MEM_READ_WRITE | CL_MEM_COPY_HOST_PTR, std::max<std::size_t>(bytes, 1),
                            const_cast<void*>(data));
    });
    return buffer;
}

// Everything a slab launch shares across slabs for one group of views.
struct SlabJob {
    ClRuntime& runtime;
    const Volume& volume;
    const KernelConfig& config;
    Interpolation interpolation;
    VhLaunch launch;
    std::vector<VhView> views;
    std::vector<std::int64_t> bounds;
    cl::Buffer tf, class_table, sums, counts, extras;
    std::uint64_t uploads = 0, largest_slab_bytes = 0;
    double kernel_ms = 0.0;

    // One launch over slab s with the state buffers given.
    void run(int s, const cl::Buffer& state_real, const cl::Buffer& state_int, bool carry_runs) {
        const int slabs = static_cast<int>(bounds.size()) - 1;
        const Volume part = slab_volume(volume, bounds[s], bounds[s + 1]);
        largest_slab_bytes = std::max<std::uint64_t>(largest_slab_bytes, part.data.size());
        const DeviceVolume device(runtime, part);
        ++uploads;
        VhSlabLaunch slab{};
        slab.grid = launch;
        for (int a = 0; a < 3; ++a) slab.slab_dims[a] = static_cast<vh_int>(part.dims[a]);
        slab.z0 = static_cast<vh_int>(std::max<std::int64_t>(0, bounds[s] - 1));
        slab.z_lo = static_cast<float>(bounds[s]) - 0.5f;  // exact: a layer index below 2^23 minus one half
        slab.z_hi = static_cast<float>(bounds[s + 1]) - 0.5f;
        slab.first = s == 0;
        slab.last = s == slabs - 1;
        slab.carry_runs = carry_runs ? 1 : 0;
        const cl::Buffer view_buffer = input_buffer(runtime, views, "views");
        const cl::Program program =
            runtime.program("slab_visibility.cl", visibility_build_options(part, interpolation, config));
        const auto t0 = Clock::now();
        KernelLaunch(runtime, program, "slab_histogram")
            .args(device.buffer(), tf, class_table, view_buffer, slab, state_real, state_int, sums, counts, extras)
            .run(visibility_range(config, launch.width, launch.height, views.size()));
        kernel_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
};

// The order rays of a view with this z step cross the slabs (front to back).
std::vector<int> crossing_order(int slabs, float step_z) {
    std::vector<int> order(static_cast<std::size_t>(slabs));
    for (int s = 0; s < slabs; ++s) order[static_cast<std::size_t>(s)] = step_z < 0.0f ? slabs - 1 - s : s;
    return order;
}

}  // namespace

std::vector<std::int64_t> slab_bounds(std::int64_t nz, int slabs) {
    if (slabs < 1 || slabs > nz)
        throw UsageError("--slabs must be between 1 and the volume's " + std::to_string(nz) + " z layers (got " +
                         std::to_string(slabs) + ")");
    std::vector<std::int64_t> bounds;
    for (int s = 0; s <= slabs; ++s) bounds.push_back(nz * s / slabs);
    return bounds;
}

Volume slab_volume(const Volume& volume, std::int64_t z_begin, std::int64_t z_end) {
    const std::int64_t lo = std::max<std::int64_t>(0, z_begin - 1), hi = std::min(volume.dims[2], z_end + 1);
    Volume out;
    out.path = volume.path;
    out.dims = {volume.dims[0], volume.dims[1], hi - lo};
    out.spacing = volume.spacing;
    out.type = volume.type;
    const std::size_t layer = static_cast<std::size_t>(volume.dims[0] * volume.dims[1]) * voxel_size(volume.type);
    out.data = VoxelBytes(volume.data.begin() + static_cast<std::ptrdiff_t>(layer * lo),
                          volume.data.begin() + static_cast<std::ptrdiff_t>(layer * hi));
    return out;
}

SlabRun compute_in_slabs(ClRuntime& runtime, const Volume& volume, KernelConfig config, const TfTable& tf,
                         const HistogramSettings& settings, const std::vector<View>& views, int slabs, SlabMode mode) {
    validate(settings);
    validate(tf, "transfer function");
    if (!runtime.info().fp64) config.double_accumulation = false;
    SlabRun result;
    if (views.empty()) return result;
    const std::vector<std::int64_t> bounds = slab_bounds(volume.dims[2], slabs);
    const std::pair<double, double> range = settings.range ? *settings.range : volume.min_max();
    const ViewGeometry g0 = make_view_geometry(volume, views[0], settings.step, settings.ray_spacing);
    const double fixed_scale = std::ldexp(1.0, fixed_bits_for(g0, config.max_fixed_bits));
    VhLaunch launch = sampling_launch(volume, g0, settings, range, fixed_scale);
    launch.tf_rows = tf.rows;
    launch.tf_row_kind = tf_row_kind(tf.row_kind);
    const std::vector<double> pairs = corrected_tf_pairs(tf, settings.step);
    const std::vector<float> pairs_float(pairs.begin(), pairs.end());
    const std::size_t bins = static_cast<std::size_t>(settings.bins);
    const std::size_t rays_per_view = static_cast<std::size_t>(launch.width) * static_cast<std::size_t>(launch.height);
    const bool dbl = config.double_accumulation;

    // Views grouped by the direction they cross the slabs (z step up or flat, down): one sequence of launches each.
    std::vector<VhView> all;
    for (std::size_t i = 0; i < views.size(); ++i)
        all.push_back(kernel_view(make_view_geometry(volume, views[i], settings.step, settings.ray_spacing), volume,
                                  static_cast<int>(i)));
    result.views.resize(views.size());
    for (int down = 0; down <= 1; ++down) {
        std::vector<std::size_t> members;
        for (std::size_t i = 0; i < all.size(); ++i)
            if ((all[i].step[2] < 0.0f) == (down == 1)) members.push_back(i);
        if (members.empty()) continue;
        const std::size_t nv = members.size(), rays = nv * rays_per_view;
        SlabJob job{runtime, volume, config, settings.interpolation, launch, {}, bounds, {}, {}, {}, {}, {}};
        for (std::size_t i : members) job.views.push_back(all[i]);
        job.tf = dbl ? input_buffer(runtime, pairs, "tf pairs") : input_buffer(runtime, pairs_float, "tf pairs");
        const std::vector<std::uint16_t> classes = value_class_table(volume, settings, range, config);
        job.class_table = input_buffer(runtime, classes, "class table");
        auto zero_outputs = [&] {
            job.sums = zeroed_buffer(runtime, nv * bins * sizeof(cl_ulong), "visibility sums");
            job.counts = zeroed_buffer(runtime, nv * bins * sizeof(cl_ulong), "sample counts");
            job.extras = zeroed_buffer(runtime, nv * VH_EXTRA_COUNT * sizeof(cl_ulong), "ray extras");
        };
        const std::vector<int> order = crossing_order(slabs, down ? -1.0f : 1.0f);
        const std::vector<std::int32_t> ints = fresh_ints(rays);
        auto real_state = [&](const std::vector<double>* t, const std::vector<double>* o) {
            if (dbl) {
                const std::vector<double> r = fresh_reals<double>(rays, t, o);
                return read_write_copy(runtime, r.data(), r.size() * sizeof(double), "slab ray state");
            }
            const std::vector<float> r = fresh_reals<float>(rays, t, o);
            return read_write_copy(runtime, r.data(), r.size() * sizeof(float), "slab ray state");
        };
        if (mode == SlabMode::Carry) {
            zero_outputs();
            const cl::Buffer state_real = real_state(nullptr, nullptr);
            const cl::Buffer state_int = read_write_copy(runtime, ints.data(), ints.size() * 4, "slab ray flags");
            for (int s : order) job.run(s, state_real, state_int, true);
        } else {
            // Pass 1: each slab from T = 1; its outgoing T and opacity 1 - T per ray.
            std::vector<std::vector<double>> slab_t(static_cast<std::size_t>(slabs)), slab_o(slab_t.size());
            for (int s = 0; s < slabs; ++s) {
                zero_outputs();  // pass 1's histograms are not used
                const cl::Buffer state_real = real_state(nullptr, nullptr);
                const cl::Buffer state_int = read_write_copy(runtime, ints.data(), ints.size() * 4, "slab ray flags");
                job.run(s, state_real, state_int, false);
                std::vector<double> t(rays), o(rays);
                if (dbl) {
                    const auto r = read_buffer<double>(runtime, state_real, rays * kStateReals, "slab ray state");
                    for (std::size_t i = 0; i < rays; ++i) {
                        t[i] = r[i * kStateReals];
                        o[i] = 1.0 - t[i];
                    }
                } else {
                    const auto r = read_buffer<float>(runtime, state_real, rays * kStateReals, "slab ray state");
                    for (std::size_t i = 0; i < rays; ++i) {
                        t[i] = r[i * kStateReals];
                        o[i] = r[i * kStateReals + 1] < 0.5f ? r[i * kStateReals + 1] : 1.0 - t[i];
                    }
                }
                slab_t[static_cast<std::size_t>(s)] = std::move(t);
                slab_o[static_cast<std::size_t>(s)] = std::move(o);
            }
            // The exclusive front-to-back product: T_in(s) = prod of T over the slabs before s; opacity composes as
            // 1 - (1 - a)(1 - b) = a + b - a b, accurate while small.
            zero_outputs();
            std::vector<double> t_in(rays, 1.0), o_in(rays, 0.0);
            for (int s : order) {
                const cl::Buffer state_real = real_state(&t_in, &o_in);
                const cl::Buffer state_int = read_write_copy(runtime, ints.data(), ints.size() * 4, "slab ray flags");
                job.run(s, state_real, state_int, false);
                const auto& t = slab_t[static_cast<std::size_t>(s)];
                const auto& o = slab_o[static_cast<std::size_t>(s)];
                for (std::size_t i = 0; i < rays; ++i) {
                    t_in[i] *= t[i];
                    o_in[i] = o_in[i] + o[i] - o_in[i] * o[i];
                }
            }
            result.boundary_bytes = rays_per_view * 2 * sizeof(double);
        }
        const auto sums = read_buffer<std::uint64_t>(runtime, job.sums, nv * bins, "visibility sums");
        const auto counts = read_buffer<std::uint64_t>(runtime, job.counts, nv * bins, "sample counts");
        const auto extras = read_buffer<std::uint64_t>(runtime, job.extras, nv * VH_EXTRA_COUNT, "ray extras");
        for (std::size_t j = 0; j < nv; ++j) {
            ViewHistogram& h = result.views[members[j]];
            h.view = views[members[j]];
            h.visibility_sum.resize(bins);
            h.count.resize(bins);
            for (std::size_t b = 0; b < bins; ++b) {
                h.visibility_sum[b] = static_cast<double>(sums[j * bins + b]) / fixed_scale;
                h.count[b] = counts[j * bins + b];
            }
            h.ray_opacity_sum = static_cast<double>(extras[j * VH_EXTRA_COUNT + VH_EXTRA_OPACITY]) / fixed_scale;
            h.terminated_rays = extras[j * VH_EXTRA_COUNT + VH_EXTRA_TERMINATED];
            h.ert_bound = settings.ert * static_cast<double>(h.terminated_rays);
            finish_means(h);
        }
        result.uploads += job.uploads;
        result.largest_slab_bytes = std::max(result.largest_slab_bytes, job.largest_slab_bytes);
        result.kernel_ms += job.kernel_ms;
    }
    return result;
}

int slabs_for_device(const ClRuntime& runtime, const Volume& volume) {
    const DeviceInfo& info = runtime.info();
    const std::uint64_t bytes = volume.data.size();
    // Half the global memory for the volume part, the rest for TF, state and histograms (as a margin).
    const std::uint64_t budget = std::min(info.max_allocation, info.global_memory / 2);
    if (bytes <= budget) return 1;
    const std::int64_t nz = volume.dims[2];
    const std::uint64_t layer = bytes / static_cast<std::uint64_t>(std::max<std::int64_t>(nz, 1));
    for (std::int64_t k = 2; k <= nz; ++k) {
        const std::int64_t layers = (nz + k - 1) / k + 2;  // the largest slab with its ghost layers
        if (static_cast<std::uint64_t>(layers) * layer <= budget) return static_cast<int>(k);
    }
    throw Error("the volume " + volume.path + " does not fit the device " + runtime.description() +
                " even as slabs of one layer (" + std::to_string(3 * layer) + " bytes)");
}

}  // namespace vh

// The slab_histogram launches of kernels/slab_visibility.cl: slabs uploaded one at a time, ray state carried between
// them (Carry) or restarted from the exclusive sum of the slabs' optical-depth images (TwoPass, TwoPassSlabs).
#include "render/slab_visibility.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

#include "cl/device_memory.hpp"
#include "cl/kernel_launch.hpp"
#include "core/error.hpp"
#include "render/brick_class_codes.hpp"
#include "render/cpu_reference.hpp"
#include "render/kernel_view.hpp"
#include "render/view_geometry.hpp"
#include "render/visibility.hpp"

namespace vh {

namespace {

constexpr std::size_t kStateReals = 6, kStateInts = 4;  // VH_SLAB_REALS, VH_SLAB_INTS of slab_visibility.cl
static_assert(kDepthFractionBits == VH_DEPTH_FRACTION_BITS &&
                  kDepthOpaque == std::uint64_t{VH_DEPTH_OPAQUE_TAU} << VH_DEPTH_FRACTION_BITS,
              "the host's depth images must be the kernel's");

using Clock = std::chrono::steady_clock;

int tf_row_kind(TfRows rows) {
    return rows == TfRows::Single ? VH_TF_SINGLE : rows == TfRows::PerSlice ? VH_TF_PER_SLICE : VH_TF_PER_VIEW;
}

// Per-ray state of `rays` rays in the accumulation precision: T = 1, no opacity, no compensations (Carry mode; the
// two passes set their state on the device, slab_state_init).
template <typename Real>
std::vector<Real> fresh_reals(std::size_t rays) {
    std::vector<Real> out(rays * kStateReals, Real(0));
    for (std::size_t r = 0; r < rays; ++r) out[r * kStateReals] = Real(1);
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

// What every slab launch of a run shares, and the views grouped by the direction they cross the slabs.
struct SlabSetup {
    VhLaunch launch{};
    std::vector<double> pairs;
    std::vector<std::uint16_t> classes;
    std::vector<std::int32_t> alpha_prefix;  // alpha_prefix_table (the adaptive march's class codes)
    double fixed_scale = 1.0;
    std::size_t bins = 0, rays_per_view = 0;
    bool dbl = true;
    std::vector<VhView> views;                       // every view, kernel form
    std::vector<std::vector<std::size_t>> members;   // per non-empty group (z step up or flat; down): view indices
    std::vector<bool> descends;
};

SlabSetup make_setup(const ClRuntime& runtime, const Volume& volume, KernelConfig& config, const TfTable& tf,
                     const HistogramSettings& settings, std::pair<double, double> range, const std::vector<View>& views) {
    validate(settings);
    validate(tf, "transfer function");
    if (!runtime.info().fp64) config.double_accumulation = false;
    SlabSetup s;
    const ViewGeometry g0 = make_view_geometry(volume, views[0], settings.step, settings.ray_spacing);
    s.fixed_scale = std::ldexp(1.0, fixed_bits_for(g0, config.max_fixed_bits));
    s.launch = sampling_launch(volume, g0, settings, range, s.fixed_scale);
    s.launch.tf_rows = tf.rows;
    s.launch.tf_row_kind = tf_row_kind(tf.row_kind);
    s.pairs = corrected_tf_pairs(tf, settings.step);
    s.classes = value_class_table(volume, settings, range, config);
    s.alpha_prefix = alpha_prefix_table(s.pairs, tf.entries, tf.rows, tf.row_kind == TfRows::PerSlice,
                                        config.double_accumulation);
    s.bins = static_cast<std::size_t>(settings.bins);
    s.rays_per_view = static_cast<std::size_t>(s.launch.width) * static_cast<std::size_t>(s.launch.height);
    s.dbl = config.double_accumulation;
    for (std::size_t i = 0; i < views.size(); ++i)
        s.views.push_back(kernel_view(make_view_geometry(volume, views[i], settings.step, settings.ray_spacing), volume,
                                      static_cast<int>(i)));
    for (int down = 0; down <= 1; ++down) {
        std::vector<std::size_t> members;
        for (std::size_t i = 0; i < s.views.size(); ++i)
            if ((s.views[i].step[2] < 0.0f) == (down == 1)) members.push_back(i);
        if (members.empty()) continue;
        s.members.push_back(std::move(members));
        s.descends.push_back(down == 1);
    }
    return s;
}

struct Outputs {
    cl::Buffer sums, counts, extras;
};

Outputs zeroed_outputs(ClRuntime& runtime, std::size_t views, std::size_t bins) {
    return {zeroed_buffer(runtime, views * bins * sizeof(cl_ulong), "visibility sums"),
            zeroed_buffer(runtime, views * bins * sizeof(cl_ulong), "sample counts"),
            zeroed_buffer(runtime, views * VH_EXTRA_COUNT * sizeof(cl_ulong), "ray extras")};
}

// The launches of one group of views: its inputs on the device, one launch per slab and state.
struct SlabJob {
    SlabJob(ClRuntime& rt, const KernelConfig& cfg, Interpolation interp, const SlabSetup& setup,
            const std::vector<std::size_t>& members, const std::vector<std::int64_t>& slab_bounds)
        : runtime(rt), config(cfg), interpolation(interp), launch(setup.launch), bounds(slab_bounds),
          alpha_prefix(setup.alpha_prefix) {
        for (std::size_t i : members) views.push_back(setup.views[i]);
        view_buffer = input_buffer(runtime, views, "views");
        if (setup.dbl) tf = input_buffer(runtime, setup.pairs, "tf pairs");
        else tf = input_buffer(runtime, std::vector<float>(setup.pairs.begin(), setup.pairs.end()), "tf pairs");
        class_table = input_buffer(runtime, setup.classes, "class table");
    }

    ClRuntime& runtime;
    const KernelConfig& config;
    Interpolation interpolation;
    VhLaunch launch;
    std::vector<VhView> views;
    std::vector<std::int64_t> bounds;
    std::vector<std::int32_t> alpha_prefix;
    cl::Buffer view_buffer, tf, class_table;
    std::map<int, cl::Buffer> codes_by_slab;  // class_codes
    double kernel_ms = 0.0;

    // One launch over `slab` with the state and output buffers given. With the adaptive march (KernelConfig::
    // adaptive_march) the rays cross the slab brick by brick over the slab buffer's own brick grid (built on the
    // device once per uploaded slab) and its class codes for the TF; `depth_only` (pass 1 of the two passes, whose
    // counts and sums are not read) then makes the outgoing T alone.
    void run(const UploadedSlab& uploaded, const cl::Buffer& state_real, const cl::Buffer& state_int, bool carry_runs,
             const Outputs& out, bool depth_only = false) {
        const int s = uploaded.index(), slabs = static_cast<int>(bounds.size()) - 1;
        const Volume& part = uploaded.part();
        VhSlabLaunch slab{};
        slab.grid = launch;
        for (int a = 0; a < 3; ++a) slab.slab_dims[a] = static_cast<vh_int>(part.dims[a]);
        slab.z0 = static_cast<vh_int>(std::max<std::int64_t>(0, bounds[s] - 1));
        slab.z_lo = static_cast<float>(bounds[s]) - 0.5f;  // exact: a layer index below 2^23 minus one half
        slab.z_hi = static_cast<float>(bounds[s + 1]) - 0.5f;
        slab.first = s == 0;
        slab.last = s == slabs - 1;
        slab.carry_runs = carry_runs ? 1 : 0;
        const auto t0 = Clock::now();
        const cl::Program slab_program = program(part);
        const cl::Buffer codes = config.adaptive_march ? class_codes(uploaded, slab_program)
                                                       : input_buffer(runtime, nullptr, 0, "brick class codes");
        KernelLaunch(runtime, slab_program, "slab_histogram")
            .args(uploaded.device().buffer(), tf, class_table, view_buffer, slab, state_real, state_int, out.sums,
                  out.counts, out.extras, codes, static_cast<cl_int>(depth_only && config.adaptive_march ? 1 : 0))
            .run(visibility_range(config, launch.width, launch.height, views.size()));
        kernel_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }

    // The class codes of slab s's brick grid for this job's TF, made at its first launch and kept for the next (the
    // second of the two passes): 4 bytes per brick and TF row.
    const cl::Buffer& class_codes(const UploadedSlab& uploaded, const cl::Program& slab_program) {
        auto it = codes_by_slab.find(uploaded.index());
        if (it == codes_by_slab.end())
            it = codes_by_slab
                     .emplace(uploaded.index(),
                              brick_class_codes(runtime, slab_program, *uploaded.device().brick_grid(config.brick_size),
                                                class_table, launch, alpha_prefix))
                     .first;
        return it->second;
    }

    cl::Program program(const Volume& part) const {
        return runtime.program("slab_visibility.cl", visibility_build_options(part, interpolation, config));
    }

    // slab_state_init / slab_state_depth over `rays` rays (1D, rounded up to whole groups of kStateGroup).
    void state_kernel(const Volume& part, const char* name, const cl::Buffer& a, const cl::Buffer& b,
                      const cl::Buffer& c, std::size_t rays, bool init, bool use_depth) {
        constexpr std::size_t kStateGroup = 64;
        LaunchRange range;
        range.local[0] = kStateGroup;
        range.global[0] = std::max<std::size_t>(1, (rays + kStateGroup - 1) / kStateGroup) * kStateGroup;
        KernelLaunch launch(runtime, program(part), name);
        if (init) launch.args(a, static_cast<cl_int>(use_depth ? 1 : 0), static_cast<cl_ulong>(rays), b, c);
        else launch.args(a, static_cast<cl_ulong>(rays), b);
        kernel_ms += launch.run(range);
    }

    cl::Buffer real_state(bool dbl, std::size_t rays) const {
        if (dbl) {
            const std::vector<double> r = fresh_reals<double>(rays);
            return read_write_copy(runtime, r.data(), r.size() * sizeof(double), "slab ray state");
        }
        const std::vector<float> r = fresh_reals<float>(rays);
        return read_write_copy(runtime, r.data(), r.size() * sizeof(float), "slab ray state");
    }
    cl::Buffer int_state(std::size_t rays) const {
        const std::vector<std::int32_t> ints = fresh_ints(rays);
        return read_write_copy(runtime, ints.data(), ints.size() * 4, "slab ray flags");
    }
};

// The order rays of a view crossing the slabs down (or up) meet them, front to back.
std::vector<int> crossing_order(int slabs, bool descends) {
    std::vector<int> order(static_cast<std::size_t>(slabs));
    for (int s = 0; s < slabs; ++s) order[static_cast<std::size_t>(s)] = descends ? slabs - 1 - s : s;
    return order;
}

// Histograms from the totals of every view (layout of TwoPassSlabs::totals).
std::vector<ViewHistogram> histograms_of(const std::vector<std::uint64_t>& totals, const std::vector<View>& views,
                                         const HistogramSettings& settings, std::size_t bins, double fixed_scale) {
    const std::size_t per_view = 2 * bins + VH_EXTRA_COUNT;
    if (totals.size() != per_view * views.size())
        throw Error("slab totals of " + std::to_string(totals.size()) + " numbers for " + std::to_string(views.size()) +
                    " views");
    std::vector<ViewHistogram> out(views.size());
    for (std::size_t v = 0; v < views.size(); ++v) {
        const std::uint64_t* t = totals.data() + v * per_view;
        ViewHistogram& h = out[v];
        h.view = views[v];
        h.visibility_sum.resize(bins);
        h.count.resize(bins);
        for (std::size_t b = 0; b < bins; ++b) {
            h.visibility_sum[b] = static_cast<double>(t[b]) / fixed_scale;
            h.count[b] = t[bins + b];
        }
        h.ray_opacity_sum = static_cast<double>(t[2 * bins + VH_EXTRA_OPACITY]) / fixed_scale;
        h.terminated_rays = t[2 * bins + VH_EXTRA_TERMINATED];
        h.ert_bound = settings.ert * static_cast<double>(h.terminated_rays);
        finish_means(h);
    }
    return out;
}

// Adds group outputs (views `members`) into totals laid out per view.
void add_outputs(ClRuntime& runtime, const Outputs& out, const std::vector<std::size_t>& members, std::size_t bins,
                 std::vector<std::uint64_t>& totals) {
    const std::size_t nv = members.size(), per_view = 2 * bins + VH_EXTRA_COUNT;
    const auto sums = read_buffer<std::uint64_t>(runtime, out.sums, nv * bins, "visibility sums");
    const auto counts = read_buffer<std::uint64_t>(runtime, out.counts, nv * bins, "sample counts");
    const auto extras = read_buffer<std::uint64_t>(runtime, out.extras, nv * VH_EXTRA_COUNT, "ray extras");
    for (std::size_t j = 0; j < nv; ++j) {
        std::uint64_t* t = totals.data() + members[j] * per_view;
        for (std::size_t b = 0; b < bins; ++b) {
            t[b] += sums[j * bins + b];
            t[bins + b] += counts[j * bins + b];
        }
        for (std::size_t e = 0; e < VH_EXTRA_COUNT; ++e) t[2 * bins + e] += extras[j * VH_EXTRA_COUNT + e];
    }
}

// The sample statistics of the totals (layout of TwoPassSlabs::totals) into `run`.
void add_sample_stats(const std::vector<std::uint64_t>& totals, std::size_t bins, SlabRun& run) {
    const std::size_t per_view = 2 * bins + VH_EXTRA_COUNT;
    for (std::size_t v = 0; v + per_view <= totals.size(); v += per_view) {
        for (std::size_t b = 0; b < bins; ++b) run.samples += totals[v + bins + b];
        run.samples_sampled += totals[v + 2 * bins + VH_EXTRA_SAMPLED];
        run.samples_composited += totals[v + 2 * bins + VH_EXTRA_COMPOSITED];
    }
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

void add_depths(DepthImage& into, const DepthImage& from) {
    if (into.size() != from.size())
        throw Error("depth images of " + std::to_string(into.size()) + " and " + std::to_string(from.size()) + " rays");
    for (std::size_t i = 0; i < into.size(); ++i) into[i] = depth_sum(into[i], from[i]);
}

std::uint64_t optical_depth(double transmittance, double opacity) {
    // tau = -ln T, from the opacity where it is the accurate one (log1p near T = 1)
    const double tau = opacity >= 0.0 && opacity < 0.5 ? -std::log1p(-opacity) : -std::log(transmittance);
    if (!(tau > 0.0)) return 0;  // T = 1 (or a rounding above it)
    const double fixed = std::ldexp(tau, kDepthFractionBits);
    if (!(fixed < static_cast<double>(kDepthOpaque))) return kDepthOpaque;  // T = 0 or below exp(-1024)
    return static_cast<std::uint64_t>(std::nearbyint(fixed));
}

double depth_transmittance(std::uint64_t depth) {
    if (depth >= kDepthOpaque) return 0.0;
    return std::exp(-std::ldexp(static_cast<double>(depth), -kDepthFractionBits));
}

double depth_opacity(std::uint64_t depth) {
    if (depth >= kDepthOpaque) return 1.0;
    return -std::expm1(-std::ldexp(static_cast<double>(depth), -kDepthFractionBits));
}

UploadedSlab::UploadedSlab(ClRuntime& runtime, const Volume& volume, const std::vector<std::int64_t>& bounds, int s)
    : index_(s), part_(slab_volume(volume, bounds.at(static_cast<std::size_t>(s)), bounds.at(static_cast<std::size_t>(s) + 1))),
      device_(runtime, part_) {}

struct TwoPassSlabs::Group {
    Group(ClRuntime& runtime, const KernelConfig& config, Interpolation interpolation, const SlabSetup& setup,
          std::vector<std::size_t> views, bool down, const std::vector<std::int64_t>& bounds)
        : members(std::move(views)), descends(down), job(runtime, config, interpolation, setup, members, bounds),
          outputs(zeroed_outputs(runtime, members.size(), setup.bins)),
          scratch(zeroed_outputs(runtime, members.size(), setup.bins)), rays(members.size() * setup.rays_per_view),
          state_real(output_buffer(runtime, rays * kStateReals * (setup.dbl ? 8 : 4), "slab ray state")),
          state_int(output_buffer(runtime, rays * kStateInts * 4, "slab ray flags")),
          depth(output_buffer(runtime, rays * sizeof(std::uint64_t), "slab depth image")) {}
    std::vector<std::size_t> members;
    bool descends;
    SlabJob job;
    Outputs outputs, scratch;  // pass 2's sums; pass 1's (not read)
    std::size_t rays;
    cl::Buffer state_real, state_int, depth;  // the rays' state and depth image, on the device between launches
};

TwoPassSlabs::TwoPassSlabs(ClRuntime& runtime, const Volume& volume, KernelConfig config, const TfTable& tf,
                           const HistogramSettings& settings, std::pair<double, double> range,
                           const std::vector<View>& views, int slabs)
    : bounds_(slab_bounds(volume.dims[2], slabs)), views_(views), settings_(settings) {
    if (views.empty()) return;
    const SlabSetup setup = make_setup(runtime, volume, config, tf, settings, range, views);
    fixed_scale_ = setup.fixed_scale;
    rays_per_view_ = setup.rays_per_view;
    double_ = setup.dbl;
    config_ = config;
    for (std::size_t g = 0; g < setup.members.size(); ++g)
        groups_.push_back(std::make_unique<Group>(runtime, config_, settings.interpolation, setup, setup.members[g],
                                                  setup.descends[g], bounds_));
}

TwoPassSlabs::~TwoPassSlabs() = default;

int TwoPassSlabs::groups() const { return static_cast<int>(groups_.size()); }
bool TwoPassSlabs::descends(int g) const { return groups_.at(static_cast<std::size_t>(g))->descends; }
std::size_t TwoPassSlabs::rays(int g) const {
    return groups_.at(static_cast<std::size_t>(g))->members.size() * rays_per_view_;
}

DepthImage TwoPassSlabs::depth(int g, const UploadedSlab& slab) {
    Group& group = *groups_.at(static_cast<std::size_t>(g));
    ClRuntime& runtime = group.job.runtime;
    const Volume& part = slab.part();
    group.job.state_kernel(part, "slab_state_init", group.depth, group.state_real, group.state_int, group.rays, true,
                           false);
    group.job.run(slab, group.state_real, group.state_int, false, group.scratch, true);
    group.job.state_kernel(part, "slab_state_depth", group.state_real, group.depth, group.depth, group.rays, false,
                           false);
    return read_buffer<std::uint64_t>(runtime, group.depth, group.rays, "slab depth image");
}

void TwoPassSlabs::accumulate(int g, const UploadedSlab& slab, const DepthImage& incoming) {
    Group& group = *groups_.at(static_cast<std::size_t>(g));
    if (incoming.size() != group.rays)
        throw Error("incoming depth image of " + std::to_string(incoming.size()) + " rays for " +
                    std::to_string(group.rays));
    ClRuntime& runtime = group.job.runtime;
    cl_call(runtime, "clEnqueueWriteBuffer(slab depth image)", [&] {
        if (!incoming.empty())
            runtime.queue().enqueueWriteBuffer(group.depth, CL_TRUE, 0, incoming.size() * sizeof(std::uint64_t),
                                               incoming.data());
    });
    group.job.state_kernel(slab.part(), "slab_state_init", group.depth, group.state_real, group.state_int, group.rays,
                           true, true);
    group.job.run(slab, group.state_real, group.state_int, false, group.outputs);
}

std::vector<std::uint64_t> TwoPassSlabs::totals() const {
    const std::size_t bins = static_cast<std::size_t>(settings_.bins);
    std::vector<std::uint64_t> out(views_.size() * (2 * bins + VH_EXTRA_COUNT), 0);
    for (const auto& group : groups_) add_outputs(group->job.runtime, group->outputs, group->members, bins, out);
    return out;
}

std::vector<ViewHistogram> TwoPassSlabs::histograms(const std::vector<std::uint64_t>& totals) const {
    return histograms_of(totals, views_, settings_, static_cast<std::size_t>(settings_.bins), fixed_scale_);
}

double TwoPassSlabs::kernel_ms() const {
    double ms = 0.0;
    for (const auto& group : groups_) ms += group->job.kernel_ms;
    return ms;
}

SlabRun compute_in_slabs(ClRuntime& runtime, const Volume& volume, KernelConfig config, const TfTable& tf,
                         const HistogramSettings& settings, const std::vector<View>& views, int slabs, SlabMode mode,
                         ProgressSink* progress) {
    validate(settings);
    validate(tf, "transfer function");
    SlabRun result;
    if (views.empty()) return result;
    const std::pair<double, double> range = settings.range ? *settings.range : volume.min_max();
    const std::vector<std::int64_t> bounds = slab_bounds(volume.dims[2], slabs);
    std::uint64_t launches_done = 0, launches_total = 0;
    auto advance = [&] {
        if (progress) progress->advance(++launches_done, launches_total);
    };
    auto upload = [&](int s) {
        auto slab = std::make_unique<UploadedSlab>(runtime, volume, bounds, s);
        ++result.uploads;
        result.largest_slab_bytes = std::max<std::uint64_t>(result.largest_slab_bytes, slab->part().data.size());
        return slab;
    };
    if (mode == SlabMode::TwoPass) {
        // Out of core on one device: each slab uploaded for its pass-1 march and again for pass 2, per group.
        TwoPassSlabs passes(runtime, volume, config, tf, settings, range, views, slabs);
        launches_total = 2 * static_cast<std::uint64_t>(passes.groups()) * static_cast<std::uint64_t>(slabs);
        if (progress) progress->advance(0, launches_total);
        for (int g = 0; g < passes.groups(); ++g) {
            std::vector<DepthImage> depths(static_cast<std::size_t>(slabs));
            for (int s = 0; s < slabs; ++s) {
                depths[static_cast<std::size_t>(s)] = passes.depth(g, *upload(s));
                advance();
            }
            DepthImage incoming(passes.rays(g), 0);  // exclusive front-to-back sum of the depths
            for (int s : crossing_order(slabs, passes.descends(g))) {
                passes.accumulate(g, *upload(s), incoming);
                add_depths(incoming, depths[static_cast<std::size_t>(s)]);
                advance();
            }
        }
        const std::vector<std::uint64_t> totals = passes.totals();
        result.views = passes.histograms(totals);
        add_sample_stats(totals, static_cast<std::size_t>(settings.bins), result);
        result.boundary_bytes = passes.rays_per_view() * sizeof(std::uint64_t);
        result.kernel_ms = passes.kernel_ms();
        return result;
    }
    const SlabSetup setup = make_setup(runtime, volume, config, tf, settings, range, views);
    std::vector<std::uint64_t> totals(views.size() * (2 * setup.bins + VH_EXTRA_COUNT), 0);
    launches_total = static_cast<std::uint64_t>(setup.members.size()) * static_cast<std::uint64_t>(slabs);
    if (progress) progress->advance(0, launches_total);
    for (std::size_t g = 0; g < setup.members.size(); ++g) {
        // The whole ray state stays on the device while the group's slabs run in the order its rays cross them.
        SlabJob job(runtime, config, settings.interpolation, setup, setup.members[g], bounds);
        const std::size_t rays = setup.members[g].size() * setup.rays_per_view;
        const Outputs out = zeroed_outputs(runtime, setup.members[g].size(), setup.bins);
        const cl::Buffer state_real = job.real_state(setup.dbl, rays);
        const cl::Buffer state_int = job.int_state(rays);
        for (int s : crossing_order(slabs, setup.descends[g])) {
            job.run(*upload(s), state_real, state_int, true, out);
            advance();
        }
        add_outputs(runtime, out, setup.members[g], setup.bins, totals);
        result.kernel_ms += job.kernel_ms;
    }
    result.views = histograms_of(totals, views, settings, setup.bins, setup.fixed_scale);
    add_sample_stats(totals, setup.bins, result);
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

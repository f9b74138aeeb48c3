// The single_tf_pairs and single_tf_groups (or single_tf_walk) launches of kernels/single_tf.cl, and the compaction
// of a run cache.
#include "render/single_tf.hpp"

#include <chrono>
#include <cmath>
#include <unordered_map>

#include "cl/kernel_launch.hpp"
#include "render/cpu_reference.hpp"
#include "render/ray_groups.hpp"
#include "vh_types.h"

namespace vh {

namespace {
constexpr std::uint64_t kMaxPairs = 65536;  // pair ids are ushort
// single_tf_groups: the rays of a group (lockstep T chains; also the copies of the local sums; 4 measured fastest
// of 2..8 on the PoCL CPU device, bench/bench_single_tf.cpp) and the work-items the groups are split into (enough
// for the device's threads to balance). Feeds both -DVH_GROUP_RAYS and the host layout.
constexpr int kGroupRays = 4;
constexpr int kGroupItems = 64;
using Clock = std::chrono::steady_clock;
}  // namespace

std::string single_tf_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config) {
    return population_build_options(volume, interpolation, config) + " -DVH_GROUP_RAYS=" + std::to_string(kGroupRays);
}

std::shared_ptr<const SingleTfCache> compact_run_cache(const DeviceVolume& volume, const RunCache& cache,
                                                       SingleTfLayout layout) {
    const auto t0 = Clock::now();
    ClRuntime& runtime = volume.runtime();
    // RayGroups keeps kGroupRays copies of the local sums; a device with less local memory walks ray by ray.
    const std::uint64_t group_local = std::uint64_t{kGroupRays} * cache.settings.bins * sizeof(cl_ulong);
    if (layout == SingleTfLayout::RayGroups && group_local > runtime.info().local_memory) layout = SingleTfLayout::PerRay;
    const bool grouped = layout == SingleTfLayout::RayGroups;
    const std::uint64_t max_pairs = grouped ? kMaxPairs - 1 : kMaxPairs;  // RayGroups: one id for the no-op pair
    const std::vector<cl_uint> runs = read_buffer<cl_uint>(runtime, cache.runs, cache.info.runs, "runs");
    std::unordered_map<std::uint32_t, std::uint16_t> id_of;
    std::vector<cl_uint> keys;
    std::vector<cl_ushort> ids(std::max<std::size_t>(1, runs.size()), 0);
    for (std::size_t r = 0; r < runs.size(); ++r) {
        const auto [it, added] = id_of.try_emplace(runs[r], static_cast<std::uint16_t>(keys.size()));
        if (added) {
            if (keys.size() == max_pairs) return nullptr;
            keys.push_back(runs[r]);
        }
        ids[r] = it->second;
    }
    auto out = std::make_shared<SingleTfCache>();
    out->source = &cache;
    out->layout = layout;
    out->pairs = keys.size();
    const std::uint16_t noop = static_cast<std::uint16_t>(keys.size());
    if (keys.empty()) keys.push_back(1);  // a valid (unused) pair, so that the buffers are not empty
    std::vector<cl_ushort> bins(keys.size());
    for (std::size_t p = 0; p < keys.size(); ++p)
        bins[p] = static_cast<cl_ushort>(cache.partition.class_bin[keys[p] >> 16]);
    // The factors: the pairs' are rewritten per TF; the RayGroups padding pair (id `pairs`) is (1, 0) for good.
    std::vector<cl_double> factors(2 * (out->pairs + 1), 0.0);
    factors[2 * out->pairs] = 1.0;
    if (grouped) {
        bins.resize(out->pairs + 1, 0);  // the no-op pair's bin (it adds 0)
        ids.resize(runs.size());
        const std::vector<std::uint64_t> offsets =
            read_buffer<std::uint64_t>(runtime, cache.offsets, cache.info.rays + 1, "run offsets");
        std::optional<RayGroups> groups = group_rays(ids, offsets, noop, kGroupRays, kGroupItems);
        if (!groups) return nullptr;
        if (groups->runs.empty()) groups->runs.push_back(noop);  // so that the buffer is not empty
        if (groups->groups.empty()) groups->groups.assign(2, 0);
        out->runs = input_buffer(runtime, groups->runs, "pair ids of the grouped runs");
        out->groups = input_buffer(runtime, groups->groups, "ray groups");
        out->item_first = input_buffer(runtime, groups->item_first, "ray groups of the work-items");
        out->items = groups->item_first.size() - 1;
        out->walked_runs = groups->runs.size();
        out->bytes = groups->runs.size() * sizeof(cl_ushort) + groups->groups.size() * sizeof(cl_uint) +
                     groups->item_first.size() * sizeof(cl_uint);
    } else {
        out->runs = input_buffer(runtime, ids, "pair ids of the runs");
        out->walked_runs = ids.size();
        out->bytes = ids.size() * sizeof(cl_ushort);
    }
    out->pair_key = input_buffer(runtime, keys, "run pairs");
    out->pair_bin = input_buffer(runtime, bins, "bins of the run pairs");
    out->factor = output_buffer(runtime, factors.size() * sizeof(cl_double), "run pair factors");  // the kernel writes it
    cl_call(runtime, "clEnqueueWriteBuffer(run pair factors)", [&] {
        runtime.queue().enqueueWriteBuffer(out->factor, CL_TRUE, 0, factors.size() * sizeof(cl_double), factors.data());
    });
    const std::size_t table_bytes = std::max(1, cache.partition.classes) * sizeof(cl_double);
    out->alpha = output_buffer(runtime, table_bytes, "single TF alpha");
    out->keep = output_buffer(runtime, table_bytes, "single TF keep");
    out->log_keep = output_buffer(runtime, table_bytes, "single TF log keep");
    const std::size_t sum_bytes = (static_cast<std::size_t>(cache.settings.bins) + 1) * sizeof(cl_ulong);
    out->sums = output_buffer(runtime, sum_bytes, "single TF sums");
    out->bytes += keys.size() * sizeof(cl_uint) + bins.size() * sizeof(cl_ushort) + factors.size() * sizeof(cl_double) +
                  3 * table_bytes + sum_bytes;
    out->build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
}

namespace {

// The per-class tables of population.cl's lane for `tf` (render/population.cpp computes the same).
struct ClassTables {
    std::vector<double> alpha, keep, log_keep;
};
ClassTables class_tables(const RunCache& cache, const TfTable& tf) {
    const std::size_t classes = static_cast<std::size_t>(cache.partition.classes);
    const double step = cache.settings.step;
    ClassTables t{std::vector<double>(classes), std::vector<double>(classes), std::vector<double>(classes)};
    for (std::size_t c = 0; c < classes; ++c) {
        const double a = tf.alpha[cache.partition.class_entry[c]];
        const double log_through = a >= 1.0 ? -INFINITY : step * std::log1p(-a);
        t.alpha[c] = corrected_opacity(a, step);
        t.keep[c] = std::exp(log_through);
        t.log_keep[c] = log_through;
    }
    return t;
}

VhSingleTfLaunch single_tf_launch(const RunCache& cache, const SingleTfCache& compact) {
    VhSingleTfLaunch launch{};
    launch.rays = static_cast<vh_int>(cache.info.rays);
    launch.bins = static_cast<vh_int>(cache.settings.bins);
    launch.pairs = static_cast<vh_int>(compact.pairs);
    launch.fixed_scale = static_cast<vh_float>(cache.fixed_scale);
    return launch;
}

LaunchRange pairs_range(const KernelConfig& config, const SingleTfCache& compact) {
    LaunchRange pairs;
    pairs.global[0] = static_cast<std::size_t>((compact.pairs + config.population_lanes - 1) / config.population_lanes);
    return pairs;
}

// The walk of `compact`'s layout, its arguments set, ready to run or enqueue over walk_range.
KernelLaunch walk_launch(ClRuntime& runtime, const cl::Program& program, const RunCache& cache,
                         const SingleTfCache& compact, const VhSingleTfLaunch& launch, const cl::Buffer& sums) {
    const std::size_t bins = static_cast<std::size_t>(cache.settings.bins);
    if (compact.layout == SingleTfLayout::PerRay) {
        KernelLaunch walk(runtime, program, "single_tf_walk");
        walk.args(compact.runs, cache.offsets, compact.pair_bin, compact.factor, launch, sums,
                  LocalMemory{page_padded(bins * sizeof(cl_ulong))});
        return walk;
    }
    KernelLaunch walk(runtime, program, "single_tf_groups");
    walk.args(compact.runs, compact.groups, compact.item_first, compact.pair_bin, compact.factor, launch, sums,
              LocalMemory{page_padded(kGroupRays * bins * sizeof(cl_ulong))});
    return walk;
}

LaunchRange walk_range(const KernelConfig& config, const RunCache& cache, const SingleTfCache& compact) {
    if (compact.layout == SingleTfLayout::PerRay) return population_range(config, cache.info.rays);
    LaunchRange range;
    range.global[0] = static_cast<std::size_t>(compact.items);
    return range;
}

PopulationSums split_sums(std::vector<std::uint64_t> sums, Clock::time_point t_kernel) {
    PopulationSums out;
    out.lanes = 1;
    out.sums = std::move(sums);
    out.opacity.assign(1, out.sums.back());
    out.sums.pop_back();
    out.kernel_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_kernel).count();
    return out;
}

// The previous session's sequence: the tables and sums in buffers made per call, a wait after each kernel.
PopulationSums run_single_tf_per_call_buffers(const DeviceVolume& volume, const KernelConfig& config,
                                              const RunCache& cache, const SingleTfCache& compact, const TfTable& tf) {
    ClRuntime& runtime = volume.runtime();
    const std::size_t bins = static_cast<std::size_t>(cache.settings.bins);
    const ClassTables tables = class_tables(cache, tf);
    const auto t_kernel = Clock::now();
    const cl::Program program =
        runtime.program("single_tf.cl", single_tf_build_options(volume.volume(), cache.settings.interpolation, config));
    const VhSingleTfLaunch launch = single_tf_launch(cache, compact);
    const cl::Buffer alpha_buffer = input_buffer(runtime, tables.alpha, "single TF alpha");
    const cl::Buffer keep_buffer = input_buffer(runtime, tables.keep, "single TF keep");
    const cl::Buffer log_buffer = input_buffer(runtime, tables.log_keep, "single TF log keep");
    const cl::Buffer sum_buffer = zeroed_buffer(runtime, (bins + 1) * sizeof(cl_ulong), "single TF sums");  // + opacity
    if (compact.pairs > 0) {
        KernelLaunch(runtime, program, "single_tf_pairs")
            .args(compact.pair_key, launch, alpha_buffer, keep_buffer, log_buffer, compact.factor)
            .run(pairs_range(config, compact));
        walk_launch(runtime, program, cache, compact, launch, sum_buffer).run(walk_range(config, cache, compact));
    }
    return split_sums(read_buffer<std::uint64_t>(runtime, sum_buffer, bins + 1, "single TF sums"), t_kernel);
}

}  // namespace

PopulationSums run_single_tf(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                             const SingleTfCache& compact, const TfTable& tf) {
    if (config.single_tf_per_call_buffers || compact.pairs == 0)
        return run_single_tf_per_call_buffers(volume, config, cache, compact, tf);
    ClRuntime& runtime = volume.runtime();
    const std::size_t bins = static_cast<std::size_t>(cache.settings.bins);
    const ClassTables tables = class_tables(cache, tf);
    const auto t_kernel = Clock::now();
    const cl::Program program =
        runtime.program("single_tf.cl", single_tf_build_options(volume.volume(), cache.settings.interpolation, config));
    const VhSingleTfLaunch launch = single_tf_launch(cache, compact);
    // The writes, the fill and both kernels are queued without a wait (the queue is in order); the blocking read of
    // the sums is the call's one wait, and it keeps `tables` alive until the writes are done.
    cl::CommandQueue& queue = runtime.queue();
    const std::size_t table_bytes = tables.alpha.size() * sizeof(cl_double);
    cl_call(runtime, "clEnqueueWriteBuffer(single TF tables)", [&] {
        queue.enqueueWriteBuffer(compact.alpha, CL_FALSE, 0, table_bytes, tables.alpha.data());
        queue.enqueueWriteBuffer(compact.keep, CL_FALSE, 0, table_bytes, tables.keep.data());
        queue.enqueueWriteBuffer(compact.log_keep, CL_FALSE, 0, table_bytes, tables.log_keep.data());
        queue.enqueueFillBuffer(compact.sums, cl_ulong{0}, 0, (bins + 1) * sizeof(cl_ulong));
    });
    KernelLaunch(runtime, program, "single_tf_pairs")
        .args(compact.pair_key, launch, compact.alpha, compact.keep, compact.log_keep, compact.factor)
        .enqueue(pairs_range(config, compact));
    walk_launch(runtime, program, cache, compact, launch, compact.sums).enqueue(walk_range(config, cache, compact));
    return split_sums(read_buffer<std::uint64_t>(runtime, compact.sums, bins + 1, "single TF sums"), t_kernel);
}

double run_single_tf_walk_only(const DeviceVolume& volume, const KernelConfig& config, const RunCache& cache,
                               const SingleTfCache& compact) {
    ClRuntime& runtime = volume.runtime();
    const cl::Program program =
        runtime.program("single_tf.cl", single_tf_build_options(volume.volume(), cache.settings.interpolation, config));
    return walk_launch(runtime, program, cache, compact, single_tf_launch(cache, compact), compact.sums)
        .run(walk_range(config, cache, compact));
}

}  // namespace vh

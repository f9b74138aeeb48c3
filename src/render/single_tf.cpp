// The single_tf_pairs and single_tf_walk launches of kernels/single_tf.cl, and the compaction of a run cache.
#include "render/single_tf.hpp"

#include <chrono>
#include <cmath>
#include <unordered_map>

#include "cl/kernel_launch.hpp"
#include "render/cpu_reference.hpp"
#include "vh_types.h"

namespace vh {

namespace {
constexpr std::uint64_t kMaxPairs = 65536;  // pair ids are ushort
using Clock = std::chrono::steady_clock;
}  // namespace

std::shared_ptr<const SingleTfCache> compact_run_cache(const DeviceVolume& volume, const RunCache& cache) {
    const auto t0 = Clock::now();
    ClRuntime& runtime = volume.runtime();
    const std::vector<cl_uint> runs = read_buffer<cl_uint>(runtime, cache.runs, cache.info.runs, "runs");
    std::unordered_map<std::uint32_t, std::uint16_t> id_of;
    std::vector<cl_uint> keys;
    std::vector<cl_ushort> ids(std::max<std::size_t>(1, runs.size()), 0);
    for (std::size_t r = 0; r < runs.size(); ++r) {
        const auto [it, added] = id_of.try_emplace(runs[r], static_cast<std::uint16_t>(keys.size()));
        if (added) {
            if (keys.size() == kMaxPairs) return nullptr;
            keys.push_back(runs[r]);
        }
        ids[r] = it->second;
    }
    auto out = std::make_shared<SingleTfCache>();
    out->source = &cache;
    out->pairs = keys.size();
    if (keys.empty()) keys.push_back(1);  // a valid (unused) pair, so that the buffers are not empty
    std::vector<cl_ushort> bins(keys.size());
    for (std::size_t p = 0; p < keys.size(); ++p)
        bins[p] = static_cast<cl_ushort>(cache.partition.class_bin[keys[p] >> 16]);
    out->runs = input_buffer(runtime, ids, "pair ids of the runs");
    out->pair_key = input_buffer(runtime, keys, "run pairs");
    out->pair_bin = input_buffer(runtime, bins, "bins of the run pairs");
    out->factor = output_buffer(runtime, keys.size() * 2 * sizeof(cl_double), "run pair factors");
    const std::size_t table_bytes = std::max(1, cache.partition.classes) * sizeof(cl_double);
    out->alpha = output_buffer(runtime, table_bytes, "single TF alpha");
    out->keep = output_buffer(runtime, table_bytes, "single TF keep");
    out->log_keep = output_buffer(runtime, table_bytes, "single TF log keep");
    const std::size_t sum_bytes = (static_cast<std::size_t>(cache.settings.bins) + 1) * sizeof(cl_ulong);
    out->sums = output_buffer(runtime, sum_bytes, "single TF sums");
    out->bytes = ids.size() * sizeof(cl_ushort) + keys.size() * (sizeof(cl_uint) + sizeof(cl_ushort) + 2 * sizeof(cl_double)) +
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
        runtime.program("single_tf.cl", population_build_options(volume.volume(), cache.settings.interpolation, config));
    const VhSingleTfLaunch launch = single_tf_launch(cache, compact);
    const cl::Buffer alpha_buffer = input_buffer(runtime, tables.alpha, "single TF alpha");
    const cl::Buffer keep_buffer = input_buffer(runtime, tables.keep, "single TF keep");
    const cl::Buffer log_buffer = input_buffer(runtime, tables.log_keep, "single TF log keep");
    const cl::Buffer sum_buffer = zeroed_buffer(runtime, (bins + 1) * sizeof(cl_ulong), "single TF sums");  // + opacity
    if (compact.pairs > 0) {
        KernelLaunch(runtime, program, "single_tf_pairs")
            .args(compact.pair_key, launch, alpha_buffer, keep_buffer, log_buffer, compact.factor)
            .run(pairs_range(config, compact));
        KernelLaunch(runtime, program, "single_tf_walk")
            .args(compact.runs, cache.offsets, compact.pair_bin, compact.factor, launch, sum_buffer,
                  LocalMemory{page_padded(bins * sizeof(cl_ulong))})
            .run(population_range(config, cache.info.rays));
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
        runtime.program("single_tf.cl", population_build_options(volume.volume(), cache.settings.interpolation, config));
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
    KernelLaunch(runtime, program, "single_tf_walk")
        .args(compact.runs, cache.offsets, compact.pair_bin, compact.factor, launch, compact.sums,
              LocalMemory{page_padded(bins * sizeof(cl_ulong))})
        .enqueue(population_range(config, cache.info.rays));
    return split_sums(read_buffer<std::uint64_t>(runtime, compact.sums, bins + 1, "single TF sums"), t_kernel);
}

}  // namespace vh

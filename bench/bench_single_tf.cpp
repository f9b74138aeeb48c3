// Where the time of one new TF at one view goes (kernels/single_tf.cl), on engine at view (0, 0) with the default
// settings: the engine call with the launch sequence of now (kept buffers, one wait) and of before
// (KernelConfig::single_tf_per_call_buffers) interleaved, run_single_tf and the walk kernel alone over the ray
// groups (single_tf_groups, the default layout) and one ray after the other (single_tf_walk, the previous layout)
// interleaved, a one-ray call (the fixed cost of the launches), and the work of the walk (runs visited per TF, the
// prefix sharing of the rays' run sequences). Median of several runs after a warm-up; the process's CPU time (all
// threads) beside the wall time.
// Usage: bench_single_tf [runs]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "bench_support.hpp"
#include "cl/cl_runtime.hpp"
#include "cl/kernel_launch.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "render/single_tf.hpp"

namespace {

using namespace vh;
using Clock = std::chrono::steady_clock;

double now_ms() { return std::chrono::duration<double, std::milli>(Clock::now().time_since_epoch()).count(); }
double cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// As bench/session_speed.py: 9 control points, alpha = u^3, linear between them.
TfTable random_tf(std::mt19937_64& rng, int entries) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double a[9];
    for (double& v : a) v = std::pow(u(rng), 3);
    TfTable tf;
    tf.entries = entries;
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries * 8.0;
        const int k = std::min(7, static_cast<int>(x));
        tf.alpha.push_back(a[k] + (a[k + 1] - a[k]) * (x - k));
    }
    return tf;
}

struct Stat {
    std::vector<double> wall, cpu;
    void add(double w, double c) { wall.push_back(w), cpu.push_back(c); }
    static double median(std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() / 2];
    }
    void print(const char* what) const {
        std::printf("%-34s wall median %7.3f ms  min %7.3f ms  cpu median %7.3f ms\n", what, median(wall),
                    *std::min_element(wall.begin(), wall.end()), median(cpu));
    }
};

template <typename F>
Stat measure(int runs, F&& f) {
    Stat s;
    for (int i = 0; i < runs; ++i) {
        const double w0 = now_ms(), c0 = cpu_ms();
        f(i);
        s.add(now_ms() - w0, cpu_ms() - c0);
    }
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::stoi(argv[1]) : 60;
    ClRuntime runtime(bench::device_filter());
    const Volume volume = read_volume(bench::engine_path());
    HistogramSettings settings;
    const View view{0, 0};
    std::mt19937_64 rng(1);
    std::vector<TfTable> tfs;
    for (int i = 0; i < 3 * runs + 10; ++i) tfs.push_back(random_tf(rng, settings.tf_entries));

    KernelConfig config = device_kernel_config(runtime.info().type);
    KernelConfig old_config = config;
    old_config.single_tf_per_call_buffers = true;
    HistogramEngine engine(runtime, volume, config), old_engine(runtime, volume, old_config);
    engine.compute_many({tfs[0]}, settings, view);
    old_engine.compute_many({tfs[0]}, settings, view);
    const RunCache& cache = engine.run_cache(settings, view);
    const auto compact = compact_run_cache(*engine.device_volume(), cache);
    const auto per_ray = compact_run_cache(*engine.device_volume(), cache, SingleTfLayout::PerRay);
    std::printf("%s\nengine, view (0, 0), %d bins, %d TF entries: %llu rays, %llu runs, %llu pairs, %d classes\n",
                runtime.description().c_str(), settings.bins, settings.tf_entries,
                static_cast<unsigned long long>(cache.info.rays), static_cast<unsigned long long>(cache.info.runs),
                static_cast<unsigned long long>(compact->pairs), cache.partition.classes);
    std::printf("ray groups: %llu runs walked (padding %.2f %%), %llu work-items, %.2f MB on the device, built in "
                "%.0f ms; per-ray layout %.2f MB\n",
                static_cast<unsigned long long>(compact->walked_runs),
                100.0 * (static_cast<double>(compact->walked_runs) / static_cast<double>(cache.info.runs) - 1.0),
                static_cast<unsigned long long>(compact->items), compact->bytes / 1e6, compact->build_ms,
                per_ray->bytes / 1e6);

    // Runs the walk visits per TF (early stop at T * scale < 1/4), from the host: the dependent updates per TF.
    {
        const auto ids = read_buffer<cl_ushort>(runtime, per_ray->runs, cache.info.runs, "ids");
        const auto offsets = read_buffer<cl_ulong>(runtime, cache.offsets, cache.info.rays + 1, "offsets");
        const auto keys = read_buffer<cl_uint>(runtime, per_ray->pair_key, per_ray->pairs, "keys");
        double visited = 0, walked = 0;
        const auto grouped = read_buffer<cl_ushort>(runtime, compact->runs, compact->walked_runs, "grouped ids");
        const auto groups = read_buffer<cl_uint>(runtime, compact->groups,
                                                 compact->groups.getInfo<CL_MEM_SIZE>() / sizeof(cl_uint), "groups");
        const int sample = 10;
        for (int t = 0; t < sample; ++t) {
            const TfTable& tf = tfs[t];
            std::vector<double> through(keys.size() + 1, 1.0);  // + the groups' no-op pair
            for (std::size_t p = 0; p < keys.size(); ++p) {
                const double a = tf.alpha[cache.partition.class_entry[keys[p] >> 16]];
                through[p] = a >= 1.0 ? 0.0 : std::exp((keys[p] & 0xffff) * settings.step * std::log1p(-a));
            }
            const double stop = 0.25 / cache.fixed_scale;
            for (std::uint64_t r = 0; r < cache.info.rays; ++r) {
                double tt = 1.0;
                for (std::uint64_t i = offsets[r]; i < offsets[r + 1]; ++i) {
                    ++visited;
                    tt *= through[ids[i]];
                    if (tt < stop) break;
                }
            }
            // The ray groups: rows of 4 runs until every ray of the group has T < stop (checked every 8 rows, as
            // single_tf_groups does), padding included.
            for (std::size_t g = 0; 2 * g + 1 < groups.size() && compact->walked_runs > 1; ++g) {
                double tg[4] = {1.0, 1.0, 1.0, 1.0};
                for (cl_uint i = 0; i < groups[2 * g + 1]; ++i) {
                    walked += 4;
                    for (int k = 0; k < 4; ++k) tg[k] *= through[grouped[groups[2 * g] + i * 4 + k]];
                    if ((i & 7) == 7 && std::max({tg[0], tg[1], tg[2], tg[3]}) < stop) break;
                }
            }
        }
        std::printf("runs visited per TF (mean of %d TFs): %.0f (%.1f per ray); bytes of runs %.1f MB, offsets %.1f MB\n",
                    sample, visited / sample, visited / sample / cache.info.rays, cache.info.runs * 2 / 1e6,
                    (cache.info.rays + 1) * 8 / 1e6);
        std::printf("runs walked per TF over the ray groups (4 rays, stop checked every 8 rows, padding included): %.0f\n",
                    walked / sample);
        // Prefix sharing: the distinct prefixes of the rays' run sequences (the nodes of their trie), which a walk
        // of the trie would visit once each instead of once per ray.
        std::unordered_map<std::uint64_t, std::uint32_t> child;
        std::uint32_t nodes = 0;
        for (std::uint64_t r = 0; r < cache.info.rays; ++r) {
            std::uint32_t node = 0;
            for (std::uint64_t i = offsets[r]; i < offsets[r + 1]; ++i) {
                const auto [it, added] = child.try_emplace(std::uint64_t{node} << 16 | ids[i], nodes + 1);
                nodes += added;
                node = it->second;
            }
        }
        std::printf("distinct run-sequence prefixes (trie nodes): %u of %llu runs (%.1f %%)\n", nodes,
                    static_cast<unsigned long long>(cache.info.runs), 100.0 * nodes / cache.info.runs);
    }

    std::size_t next = 1;
    for (int round = 0; round < 2; ++round) {
        measure(5, [&](int) { engine.compute_many({tfs[next++ % tfs.size()]}, settings, view); });
        measure(5, [&](int) { old_engine.compute_many({tfs[next++ % tfs.size()]}, settings, view); });
    }
    // Interleaved: new and old engine calls alternate.
    Stat fresh, old;
    for (int i = 0; i < runs; ++i) {
        double w0 = now_ms(), c0 = cpu_ms();
        engine.compute_many({tfs[next++ % tfs.size()]}, settings, view);
        fresh.add(now_ms() - w0, cpu_ms() - c0);
        w0 = now_ms(), c0 = cpu_ms();
        old_engine.compute_many({tfs[next++ % tfs.size()]}, settings, view);
        old.add(now_ms() - w0, cpu_ms() - c0);
    }
    fresh.print("compute_many, one TF (queued, kept buffers)");
    old.print("compute_many, one TF (per-call buffers, waits)");
    std::printf("ratio previous / new (median wall): %.2f, (median cpu): %.2f\n",
                Stat::median(old.wall) / Stat::median(fresh.wall), Stat::median(old.cpu) / Stat::median(fresh.cpu));
    // The two layouts interleaved: run_single_tf (tables, both kernels, readback) and the walk kernel alone.
    Stat groups_call, per_ray_call, groups_walk, per_ray_walk;
    for (int i = -3; i < runs; ++i) {
        const bool keep = i >= 0;
        for (int layout = 0; layout < 2; ++layout) {
            const SingleTfCache& c = layout == 0 ? *compact : *per_ray;
            double w0 = now_ms(), c0 = cpu_ms();
            run_single_tf(*engine.device_volume(), engine.config(), cache, c, tfs[next++ % tfs.size()]);
            if (keep) (layout == 0 ? groups_call : per_ray_call).add(now_ms() - w0, cpu_ms() - c0);
            w0 = now_ms(), c0 = cpu_ms();
            run_single_tf_walk_only(*engine.device_volume(), engine.config(), cache, c);
            if (keep) (layout == 0 ? groups_walk : per_ray_walk).add(now_ms() - w0, cpu_ms() - c0);
        }
    }
    groups_call.print("run_single_tf, ray groups");
    per_ray_call.print("run_single_tf, one ray after the other");
    groups_walk.print("walk kernel alone, ray groups");
    per_ray_walk.print("walk kernel alone, one ray after other");
    std::printf("ratio per-ray / groups (median cpu): run_single_tf %.2f, walk alone %.2f\n",
                Stat::median(per_ray_call.cpu) / Stat::median(groups_call.cpu),
                Stat::median(per_ray_walk.cpu) / Stat::median(groups_walk.cpu));
    // The fixed cost: a call over one ray (the per-ray layout walks only the rays asked for) costs what the tables,
    // launches, waits and readback cost.
    {
        RunCache empty = cache;
        empty.info.rays = 1;
        measure(runs, [&](int) { run_single_tf(*engine.device_volume(), engine.config(), empty, *per_ray, tfs[next++ % tfs.size()]); })
            .print("run_single_tf of one ray (fixed cost)");
    }
    return 0;
}

// `vishist histogram`: visibility histograms of one view or a sweep, written as JSON and/or CSV.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cl/cl_runtime.hpp"
#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "dist/slab_split.hpp"
#include "dist/view_split.hpp"
#include "io/histogram_json.hpp"
#include "render/histogram_engine.hpp"
#include "render/histogram_run.hpp"
#include "render/view_geometry.hpp"
#include "render/slab_visibility.hpp"
#include "tf/tf_table_file.hpp"

namespace vh::cli {

namespace {

struct HistogramOptions {
    VolumeOptions volume;
    SettingsOptions settings;
    std::string tf;
    double yaw = 0.0, pitch = 0.0;
    int views = 1;
    std::string json, csv, device;
    ProgressOptions progress;
    int slabs = 1;  // 0: 1 when the volume fits the device, else the fewest that fit
    std::string march = "full";
    std::string split = "views";  // what the MPI ranks split: views, or the depth slabs (dist/slab_split.hpp)
};

// The views' histograms over depth slabs uploaded in turn (render/slab_visibility.hpp); with MPI each rank takes a
// block of the views. The same histograms as the single-volume engine, bit for bit. `stats` gets this rank's
// sample statistics.
std::vector<ViewHistogram> slab_histograms(const dist::World& world, ClRuntime& runtime, const Volume& volume,
                                           const KernelConfig& config, const TfTable& table,
                                           const HistogramSettings& settings, const std::vector<View>& views,
                                           int slabs, ProgressSink* progress, SlabRun& stats) {
    const auto [first, last] = dist::block(views.size(), world.size(), world.rank());
    const std::vector<View> mine(views.begin() + static_cast<std::ptrdiff_t>(first),
                                 views.begin() + static_cast<std::ptrdiff_t>(last));
    std::vector<ViewHistogram> part;
    if (!mine.empty()) {
        stats = compute_in_slabs(runtime, volume, config, dist::rows_for_views(table, first, last), settings, mine,
                                 slabs, SlabMode::Carry, progress);
        part = std::move(stats.views);
    }
    // After the work, so that a refused --slabs gives its error line alone.
    std::fprintf(stderr, "vishist: %s in %d depth slabs of at most %lld layers (out of core)\n", volume.path.c_str(),
                 slabs, static_cast<long long>((volume.dims[2] + slabs - 1) / slabs));
    if (world.size() == 1) return part;
    std::vector<ViewHistogram> out;
    for (const std::vector<std::byte>& bytes : world.all_gather(dist::serialize(part)))
        for (ViewHistogram& h : dist::deserialize(bytes)) out.push_back(std::move(h));
    return out;
}

// The "wrote" lines of the outputs a histogram command wrote.
void print_written(const HistogramOptions& o) {
    for (const std::string* path : {&o.json, &o.csv})
        if (!path->empty()) std::fprintf(stderr, "vishist: wrote %s\n", path->c_str());
}

// --split slabs: the depth slabs across the ranks, two passes and an MPI_Exscan of depth images (docs/scale-out.md);
// the same bytes for every number of ranks, one process included.
void run_histogram_slab_split(const HistogramOptions& o, const dist::World& world) {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const HistogramSettings settings = resolve(o.settings);
    Volume volume = load_volume(o.volume);
    const TransferFunction tf = load_tf(o.tf, volume);
    ClRuntime runtime = open_runtime(o.device, static_cast<std::size_t>(world.local_rank()), volume);
    const KernelConfig config = kernel_config_for(runtime, settings, o.march);
    const int slabs = o.slabs > 0 ? o.slabs : std::max(slabs_for_device(runtime, volume), world.size());
    const auto range = settings.range ? *settings.range : volume.min_max();
    const std::vector<View> views = o.views > 1 ? view_sweep(o.views, o.pitch) : std::vector<View>{{o.yaw, o.pitch}};
    Volume header;  // the volume without its voxels, which the split drops after cutting this rank's slabs
    header.path = volume.path;
    header.dims = volume.dims;
    header.spacing = volume.spacing;
    header.type = volume.type;
    const auto t_compute = Clock::now();
    dist::SlabSplitStats stats;
    std::vector<ViewHistogram> histograms = dist::compute_slabs_across_ranks(
        world, runtime, std::move(volume), config, tf_table_for_run(o.tf, tf, settings.tf_entries, range.first, range.second),
        settings, range, views, slabs, &stats);
    const double compute_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_compute).count();
    if (!world.is_root()) return;  // rank 0 alone writes
    HistogramRun run = make_histogram_run(header, settings, range, runtime.description(), tf.source, std::move(histograms));
    run.timing_ms = {{"compute", compute_ms}, {"pass1", stats.pass1_ms}, {"exchange", stats.exchange_ms},
                     {"pass2", stats.pass2_ms}, {"reduce", stats.reduce_ms}, {"kernel", stats.kernel_ms},
                     {"total", std::chrono::duration<double, std::milli>(Clock::now() - t0).count()}};
    if (!o.json.empty()) write_histogram_json(run, o.json);
    if (!o.csv.empty()) write_histogram_csv(run, o.csv);
    if (o.json.empty() && o.csv.empty()) std::cout << to_json(run).dump(1) << "\n";
    std::fprintf(stderr,
                 "vishist: %d depth slab(s) across %d rank(s) (rank 0: slabs [%d, %d), %llu bytes uploaded); "
                 "%llu bytes per view and slab boundary, %.1f ms\n",
                 slabs, world.size(), stats.first_slab, stats.last_slab, static_cast<unsigned long long>(stats.slab_bytes),
                 static_cast<unsigned long long>(stats.boundary_bytes_per_view), compute_ms);
}

void run_histogram(const HistogramOptions& o, const dist::World& world) {
    // A wrong output path fails now, not after the work (rank 0 alone writes).
    if (world.is_root())
        for (const std::string* path : {&o.json, &o.csv})
            if (!path->empty()) check_output_path(*path);
    if (o.split == "slabs") return run_histogram_slab_split(o, world);
    const auto t0 = std::chrono::steady_clock::now();
    const HistogramSettings settings = resolve(o.settings);
    const Volume volume = load_volume(o.volume);
    const TransferFunction tf = load_tf(o.tf, volume);
    ClRuntime runtime = open_runtime(o.device, static_cast<std::size_t>(world.local_rank()), volume);
    const KernelConfig config = kernel_config_for(runtime, settings, o.march);
    if (const int slabs = o.slabs > 0 ? o.slabs : slabs_for_device(runtime, volume); slabs > 1) {
        const auto range = settings.range ? *settings.range : volume.min_max();
        const std::vector<View> views = o.views > 1 ? view_sweep(o.views, o.pitch) : std::vector<View>{{o.yaw, o.pitch}};
        // Progress in slab launches (a slab per group of views: each is one launch), rank 0 alone.
        const std::unique_ptr<ProgressReporter> progress =
            !world.is_root() ? nullptr : make_progress(o.progress, "histogram", "slab launches");
        const auto t_compute = std::chrono::steady_clock::now();
        HistogramSettings ranged = settings;  // the range scanned once, above
        ranged.range = range;
        SlabRun stats;
        HistogramRun run = make_histogram_run(
            volume, settings, range, runtime.description(), tf.source,
            slab_histograms(world, runtime, volume, config,
                            tf_table_for_run(o.tf, tf, settings.tf_entries, range.first, range.second), ranged, views,
                            slabs, progress.get(), stats));
        const double compute_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_compute).count();
        if (progress) progress->finish();
        if (!world.is_root()) return;
        run.timing_ms = {{"compute", compute_ms},
                         {"total", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()}};
        if (world.size() == 1)  // the samples read and composited (--march adaptive counts some by brick)
            for (const auto& [name, value] : {std::pair{"kernel", stats.kernel_ms},
                                              std::pair{"samples", static_cast<double>(stats.samples)},
                                              std::pair{"samples_sampled", static_cast<double>(stats.samples_sampled)},
                                              std::pair{"samples_composited",
                                                        static_cast<double>(stats.samples_composited)}})
                run.timing_ms[name] = value;
        if (!o.json.empty()) write_histogram_json(run, o.json);
        if (!o.csv.empty()) write_histogram_csv(run, o.csv);
        if (o.json.empty() && o.csv.empty()) std::cout << to_json(run).dump(1) << "\n";
        std::fprintf(stderr, "vishist: %zu view(s), %d bins, image %dx%d, %d samples/ray, %.1f ms\n", views.size(),
                     settings.bins, run.image_width, run.image_height, run.samples_per_ray, compute_ms);
        print_written(o);
        return;
    }
    HistogramEngine engine(runtime, volume, config);
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = tf_table_for_run(o.tf, tf, settings.tf_entries, lo, hi);
    const std::vector<View> views = o.views > 1 ? view_sweep(o.views, o.pitch) : std::vector<View>{{o.yaw, o.pitch}};
    const ViewGeometry g = make_view_geometry(volume, views.front(), settings.step, settings.ray_spacing);
    // Under mpirun rank 0 alone shows progress (of its own block of views).
    const std::unique_ptr<ProgressReporter> progress = !world.is_root() ? nullptr : make_progress(
        o.progress, "histogram", "views", static_cast<std::uint64_t>(g.width) * static_cast<std::uint64_t>(g.height));
    engine.set_progress(progress.get());
    const auto t_compute = std::chrono::steady_clock::now();
    dist::SplitTiming split;  // the views split across MPI ranks (one rank: engine.compute)
    HistogramRun run = make_histogram_run(volume, settings, {lo, hi}, runtime.description(), tf.source,
                                          dist::compute_views(world, engine, table, settings, views, &split));
    const double compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_compute).count();
    engine.set_progress(nullptr);
    if (progress) progress->finish();
    if (!world.is_root()) return;  // rank 0 alone writes
    EngineTiming t = engine.last_timing();
    t.kernel_ms = split.kernel_ms;
    t.samples = split.samples;
    run.timing_ms = {{"kernel", t.kernel_ms},
                     {"compute", compute_ms},
                     {"total", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()},
                     {"samples", t.samples},
                     {"samples_sampled", t.samples_sampled},
                     {"samples_composited", t.samples_composited},
                     {"samples_per_second", t.kernel_ms > 0 ? t.samples / (t.kernel_ms / 1000.0) : 0.0},
                     {"histograms_per_second", compute_ms > 0 ? views.size() / (compute_ms / 1000.0) : 0.0}};
    if (!o.json.empty()) write_histogram_json(run, o.json);
    if (!o.csv.empty()) write_histogram_csv(run, o.csv);
    if (o.json.empty() && o.csv.empty()) std::cout << to_json(run).dump(1) << "\n";
    std::fprintf(stderr, "vishist: %zu view(s), %d bins, image %dx%d, %d samples/ray, %.1f ms (%.1f M samples/s)\n",
                 views.size(), settings.bins, run.image_width, run.image_height, run.samples_per_ray, compute_ms,
                 t.kernel_ms > 0 ? t.samples / (t.kernel_ms * 1000.0) : 0.0);
    print_written(o);
}

}  // namespace

void add_histogram_command(CLI::App& app, const dist::World& world) {
    auto options = std::make_shared<HistogramOptions>();
    CLI::App* cmd = app.add_subcommand("histogram", "Compute visibility histograms (docs/semantics.md) for one view or a sweep");
    add_volume_options(*cmd, options->volume);
    cmd->add_option("--tf", options->tf, "Transfer function JSON (vishist or ParaView preset); default ramp alpha = x");
    add_settings_options(*cmd, options->settings);
    cmd->add_option("--yaw", options->yaw, "View yaw in degrees")->check(finite_number())->capture_default_str();
    cmd->add_option("--pitch", options->pitch, "View pitch in degrees")->check(finite_number())->capture_default_str();
    cmd->add_option("--views", options->views, "Sweep V yaws i*360/V at --pitch (1 = the single view --yaw)")
        ->check(CLI::Range(1, 100000))->capture_default_str();
    cmd->add_option("--json", options->json, "Write the histograms as JSON here (default: JSON to stdout)");
    cmd->add_option("--csv", options->csv, "Write the histograms as CSV here");
    add_device_option(*cmd, options->device);
    add_march_option(*cmd, options->march);
    add_progress_options(*cmd, options->progress);
    cmd->add_option("--slabs", options->slabs,
                    "Depth slabs along z uploaded in turn, for volumes larger than the device (0: chosen from the "
                    "device's memory, 1 when the volume fits; docs/scale-out.md)")
        ->check(CLI::Range(0, 1 << 20))->capture_default_str();
    cmd->add_option("--split", options->split,
                    "What MPI ranks split: views (each rank a block of the views, each streaming the --slabs), or "
                    "slabs (each rank a block of the --slabs depth slabs for every view, two passes with an "
                    "MPI_Exscan; 0 slabs: at least one per rank). One process with slabs runs the same two passes, "
                    "same bytes (docs/scale-out.md)")
        ->check(CLI::IsMember({"views", "slabs"}))->capture_default_str();
    cmd->callback([options, &world] { run_histogram(*options, world); });
}

}  // namespace vh::cli

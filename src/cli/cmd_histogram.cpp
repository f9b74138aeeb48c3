// `vishist histogram`: visibility histograms of one view or a sweep, written as JSON and/or CSV.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cl/cl_runtime.hpp"
#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "io/histogram_json.hpp"
#include "render/histogram_engine.hpp"
#include "render/histogram_run.hpp"

namespace vh::cli {

namespace {

struct HistogramOptions {
    VolumeOptions volume;
    SettingsOptions settings;
    std::string tf;
    double yaw = 0.0, pitch = 0.0;
    int views = 1;
    std::string json, csv, device;
    std::string precision = "double";
    std::string march = "full";
};

void run_histogram(const HistogramOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    const HistogramSettings settings = resolve(o.settings);
    const Volume volume = load_volume(o.volume);
    const TransferFunction tf = load_tf(o.tf);
    ClRuntime runtime = open_runtime(o.device);
    const KernelConfig config = kernel_config_for(runtime, o.precision, o.march);
    HistogramEngine engine(runtime, volume, config);
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = sample_table(tf, settings.tf_entries, lo, hi);
    const std::vector<View> views = o.views > 1 ? view_sweep(o.views, o.pitch) : std::vector<View>{{o.yaw, o.pitch}};
    const auto t_compute = std::chrono::steady_clock::now();
    HistogramRun run = make_histogram_run(volume, settings, {lo, hi}, runtime.description(), tf.source,
                                          engine.compute(table, settings, views));
    const double compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_compute).count();
    const EngineTiming& t = engine.last_timing();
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
    if (!o.json.empty()) std::fprintf(stderr, "vishist: wrote %s\n", o.json.c_str());
    if (!o.csv.empty()) std::fprintf(stderr, "vishist: wrote %s\n", o.csv.c_str());
}

}  // namespace

void add_histogram_command(CLI::App& app) {
    auto options = std::make_shared<HistogramOptions>();
    CLI::App* cmd = app.add_subcommand("histogram", "Compute visibility histograms (docs/semantics.md) for one view or a sweep");
    add_volume_options(*cmd, options->volume);
    cmd->add_option("--tf", options->tf, "Transfer function JSON (vishist or ParaView preset); default ramp alpha = x");
    add_settings_options(*cmd, options->settings);
    cmd->add_option("--yaw", options->yaw, "View yaw in degrees")->capture_default_str();
    cmd->add_option("--pitch", options->pitch, "View pitch in degrees")->capture_default_str();
    cmd->add_option("--views", options->views, "Sweep V yaws i*360/V at --pitch (1 = the single view --yaw)")
        ->check(CLI::Range(1, 100000))->capture_default_str();
    cmd->add_option("--json", options->json, "Write the histograms as JSON here (default: JSON to stdout)");
    cmd->add_option("--csv", options->csv, "Write the histograms as CSV here");
    add_device_option(*cmd, options->device);
    add_precision_option(*cmd, options->precision, "Accumulation precision of T and visibility on the device");
    add_march_option(*cmd, options->march);
    cmd->callback([options] { run_histogram(*options); });
}

}  // namespace vh::cli

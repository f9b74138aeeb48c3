// `vishist sweep`: the V-view figure (rendering in the centre, visibility histograms on a ring) and its JSON.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cl/cl_runtime.hpp"
#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "dist/view_split.hpp"
#include "image/ring_figure.hpp"
#include "io/histogram_json.hpp"
#include "render/histogram_engine.hpp"
#include "render/histogram_run.hpp"
#include "render/view_geometry.hpp"
#include "render/volume_renderer.hpp"

namespace vh::cli {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct SweepOptions {
    VolumeOptions volume;
    SettingsOptions settings;
    std::string tf, output, json, device, march = "full";
    int views = 72;
    double pitch = 0.0, yaw = 0.0;
    int figure_size = 1000;
    bool linear = false, shading = false;
    std::vector<double> background{0.08, 0.08, 0.09};  // the figure's background
    ProgressOptions progress;
};

void run_sweep(const SweepOptions& o, const dist::World& world) {
    const auto t0 = Clock::now();
    // A wrong output path fails now, not after the work (rank 0 alone writes).
    if (world.is_root())
        for (const std::string* path : {&o.output, &o.json})
            if (!path->empty()) check_output_path(*path);
    const HistogramSettings settings = resolve(o.settings);
    const std::vector<View> views = view_sweep(o.views, o.pitch);
    const Volume volume = load_volume(o.volume);
    const TransferFunction tf = load_tf(o.tf, volume);
    ClRuntime runtime = open_runtime(o.device, static_cast<std::size_t>(world.local_rank()), volume);
    // One upload of the volume serves the histograms and the centre rendering.
    const std::shared_ptr<const DeviceVolume> device_volume = upload_volume(runtime, volume);
    HistogramEngine engine(device_volume, kernel_config_for(runtime, settings, o.march));
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = sample_table(tf, settings.tf_entries, lo, hi);

    // All V views in one computation (launched in chunks, KernelConfig::chunk_samples).
    const ViewGeometry g = make_view_geometry(volume, views.front(), settings.step, settings.ray_spacing);
    // Under mpirun rank 0 alone shows progress (of its own block of views).
    std::unique_ptr<ProgressReporter> progress = !world.is_root() ? nullptr : make_progress(
        o.progress, "sweep", "views", static_cast<std::uint64_t>(g.width) * static_cast<std::uint64_t>(g.height));
    engine.set_progress(progress.get());
    const auto t_compute = Clock::now();
    dist::SplitTiming split;  // the views split across MPI ranks (one rank: engine.compute)
    HistogramRun run = make_histogram_run(volume, settings, {lo, hi}, runtime.description(), tf.source,
                                          dist::compute_views(world, engine, table, settings, views, &split));
    const double compute_ms = ms_since(t_compute);
    engine.set_progress(nullptr);
    progress.reset();
    if (!world.is_root()) return;  // rank 0 alone renders the centre and writes
    const double per_second = compute_ms > 0 ? views.size() / (compute_ms / 1000.0) : 0.0;

    // The centre rendering, sized to the ring's inner circle.
    RingFigureOptions figure;
    figure.size = o.figure_size;
    figure.scale = o.linear ? VisibilityScale::Linear : VisibilityScale::Log;
    figure.dataset = std::filesystem::path(volume.path).filename().string();
    figure.tf_name = std::filesystem::path(tf.source).filename().string();
    const RingLayout layout = make_ring_layout(figure, run);
    RenderSettings render;
    render.step = settings.step;
    render.tf_entries = settings.tf_entries;
    render.interpolation = settings.interpolation;
    render.range = std::make_pair(lo, hi);
    render.size = std::make_pair(layout.center_image_side(), layout.center_image_side());
    render.shading = o.shading;
    if (o.background.size() != 3) throw UsageError("--background needs R,G,B");
    for (int c = 0; c < 3; ++c) render.background[c] = o.background[c];
    const auto t_render = Clock::now();
    VolumeRenderer renderer(device_volume, settings.precision == Precision::Double);
    progress = make_progress(o.progress, "centre image", "rows");
    renderer.set_progress(progress.get());
    const RgbImage center = renderer.render(tf, render, {o.yaw, o.pitch});
    renderer.set_progress(nullptr);
    progress.reset();
    const double render_ms = ms_since(t_render);
    const auto t_figure = Clock::now();
    write_png(draw_ring_figure(run, center, figure), o.output);
    const double figure_ms = ms_since(t_figure);

    EngineTiming t = engine.last_timing();
    t.kernel_ms = split.kernel_ms;
    t.samples = split.samples;
    run.timing_ms = {{"kernel", t.kernel_ms},
                     {"compute", compute_ms},
                     {"render", render_ms},
                     {"figure", figure_ms},
                     {"total", ms_since(t0)},
                     {"samples", t.samples},
                     {"samples_per_second", t.kernel_ms > 0 ? t.samples / (t.kernel_ms / 1000.0) : 0.0},
                     {"histograms_per_second", per_second},
                     {"histograms_per_second_kernel", t.kernel_ms > 0 ? views.size() / (t.kernel_ms / 1000.0) : 0.0}};
    if (!o.json.empty()) write_histogram_json(run, o.json);
    std::fprintf(stderr,
                 "vishist: %zu views, %d bins, image %dx%d, %d samples/ray: %.1f ms in %d launch%s = %.1f histograms/s "
                 "(kernel %.1f ms, %.1f M samples/s)\n",
                 views.size(), settings.bins, run.image_width, run.image_height, run.samples_per_ray, compute_ms,
                 t.launches, t.launches == 1 ? "" : "es", per_second, t.kernel_ms,
                 t.kernel_ms > 0 ? t.samples / (t.kernel_ms * 1000.0) : 0.0);
    std::fprintf(stderr, "vishist: wrote %s\n", o.output.c_str());
    if (!o.json.empty()) std::fprintf(stderr, "vishist: wrote %s\n", o.json.c_str());
}

}  // namespace

void add_sweep_command(CLI::App& app, const dist::World& world) {
    auto options = std::make_shared<SweepOptions>();
    CLI::App* cmd = app.add_subcommand("sweep", "Visibility histograms of a V-view sweep drawn on a ring around a rendering");
    add_volume_options(*cmd, options->volume);
    cmd->add_option("--tf", options->tf, "Transfer function JSON (with colour for the rendering); default ramp");
    add_settings_options(*cmd, options->settings,
                         {{"precision", "Accumulation precision of T and visibility on the device, and of the centre "
                                        "rendering"}});
    cmd->add_option("--views", options->views, "Views V: yaws i*360/V")->check(CLI::Range(1, 100000))->capture_default_str();
    cmd->add_option("--pitch", options->pitch, "Pitch of every view, degrees")->check(finite_number())->capture_default_str();
    cmd->add_option("--yaw", options->yaw, "Yaw of the centre rendering, degrees")->check(finite_number())->capture_default_str();
    cmd->add_flag("--linear", options->linear, "Colour cells by plain mean visibility (default: log scale)");
    cmd->add_flag("--shading", options->shading, "Blinn-Phong shading in the centre rendering");
    cmd->add_option("--background", options->background, "Background of the centre rendering, R,G,B in [0,1]")
        ->delimiter(',')->expected(3)->capture_default_str();
    cmd->add_option("--figure-size", options->figure_size, "Side of the ring area in pixels")
        ->check(CLI::Range(200, 8000))->capture_default_str();
    cmd->add_option("-o,--output", options->output, "PNG file to write")->required();
    cmd->add_option("--json", options->json, "Also write the histograms (the `histogram --json` format) here");
    add_device_option(*cmd, options->device);
    add_march_option(*cmd, options->march);
    add_progress_options(*cmd, options->progress);
    cmd->callback([options, &world] { run_sweep(*options, world); });
}

}  // namespace vh::cli

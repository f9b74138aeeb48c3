// `vishist render`: one emission-absorption volume rendering (orthographic rays, docs/semantics.md) written as PNG.
#include <cstdio>

#include "cl/cl_runtime.hpp"
#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "io/json_file.hpp"
#include "tf/tf_table_file.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "image/image.hpp"
#include "render/volume_renderer.hpp"

namespace vh::cli {

namespace {

struct RenderOptions {
    VolumeOptions volume;
    std::string tf, output, device, interpolation = "trilinear", precision = "double";
    double yaw = 0.0, pitch = 0.0;
    RenderSettings settings;
    std::vector<int> size;
    std::vector<double> background{0.0, 0.0, 0.0}, range;
    ProgressOptions progress;
};

void run_render(const RenderOptions& o) {
    RenderSettings settings = o.settings;
    settings.interpolation = parse_interpolation(o.interpolation);
    if (!o.size.empty()) settings.size = std::make_pair(o.size[0], o.size[1]);
    if (!o.range.empty()) settings.range = std::make_pair(o.range[0], o.range[1]);
    if (o.background.size() != 3) throw UsageError("--background needs R,G,B");
    for (int c = 0; c < 3; ++c) settings.background[c] = o.background[c];
    validate(settings);
    check_output_path(o.output);  // a wrong output path fails now, not after the rendering
    const Volume volume = load_volume(o.volume);
    const TransferFunction tf = load_tf(o.tf, volume);
    // A TF file with an exact "table" (e.g. the depth TF of `optimize --method heuristic`) renders that table.
    if (!o.tf.empty()) settings.opacity_table = read_tf_table_if_present(o.tf);
    ClRuntime runtime = open_runtime(o.device, 0, volume);
    VolumeRenderer renderer(runtime, volume, o.precision == "double");
    const std::unique_ptr<ProgressReporter> progress = make_progress(o.progress, "render", "rows");
    renderer.set_progress(progress.get());
    const RgbImage image = renderer.render(tf, settings, {o.yaw, o.pitch});
    renderer.set_progress(nullptr);
    if (progress) progress->finish();
    write_png(image, o.output);
    std::fprintf(stderr, "vishist: rendered %dx%d in %.1f ms, wrote %s\n", image.width(), image.height(),
                 renderer.last_kernel_ms(), o.output.c_str());
}

void add_render_options(CLI::App& cmd, RenderSettings& s, std::string& interpolation, std::vector<int>& size,
                        std::vector<double>& background) {
    cmd.add_option("--step", s.step, "Sample step, in units of the smallest voxel spacing")
        ->check(CLI::PositiveNumber)->capture_default_str();
    cmd.add_option("--ray-spacing", s.ray_spacing, "Ray spacing, in units of the smallest voxel spacing (without --size)")
        ->check(CLI::PositiveNumber)->capture_default_str();
    cmd.add_option("--tf-entries", s.tf_entries, "TF table entries N")->check(CLI::Range(1, 65536))->capture_default_str();
    cmd.add_option("--interpolation", interpolation, "Sampling: " + interpolation_choices())
        ->check(CLI::IsMember(interpolation_names()))->capture_default_str();
    cmd.add_option("--size", size, "Image W H; the bounding sphere fits the smaller side (default: one pixel per ray)")
        ->expected(2)->check(CLI::Range(1, 16384));
    cmd.add_option("--background", background, "Background colour R,G,B in [0,1]")
        ->delimiter(',')->expected(3)->capture_default_str();
    cmd.add_flag("--shading", s.shading, "Gradient-based Blinn-Phong shading with a headlight");
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto options = std::make_shared<RenderOptions>();
    CLI::App* cmd = app.add_subcommand("render", "Direct volume rendering (emission-absorption, front to back) to PNG");
    add_volume_options(*cmd, options->volume);
    cmd->add_option("--tf", options->tf, "Transfer function JSON with colour; default ramp alpha = x, white");
    cmd->add_option("--yaw", options->yaw, "View yaw in degrees")->check(finite_number())->capture_default_str();
    cmd->add_option("--pitch", options->pitch, "View pitch in degrees")->check(finite_number())->capture_default_str();
    add_render_options(*cmd, options->settings, options->interpolation, options->size, options->background);
    cmd->add_option("--range", options->range, "Value range LO HI (default: the volume's min and max)")->expected(2);
    cmd->add_option("-o,--output", options->output, "PNG file to write")->required();
    add_device_option(*cmd, options->device);
    add_precision_option(*cmd, options->precision, "Ray positions and compositing precision on the device");
    add_progress_options(*cmd, options->progress);
    cmd->callback([options] { run_render(*options); });
}

}  // namespace vh::cli

// Host side of kernels/volume_renderer.cl: ray grid in double, colour/opacity tables, one launch per image.
#include "render/volume_renderer.hpp"

#include "cl/kernel_launch.hpp"
#include "render/kernel_view.hpp"
#include "vh_types.h"

namespace vh {

namespace {

void copy4(float out[4], double x, double y, double z, double w) {
    out[0] = static_cast<float>(x);
    out[1] = static_cast<float>(y);
    out[2] = static_cast<float>(z);
    out[3] = static_cast<float>(w);
}

}  // namespace

VolumeRenderer::VolumeRenderer(ClRuntime& runtime, const Volume& volume, bool double_precision)
    : VolumeRenderer(upload_volume(runtime, volume), double_precision) {}

VolumeRenderer::VolumeRenderer(std::shared_ptr<const DeviceVolume> volume, bool double_precision,
                               std::optional<KernelConfig> config)
    : volume_(std::move(volume)), double_precision_(double_precision && volume_->runtime().info().fp64),
      config_(config ? *config : device_kernel_config(volume_->runtime().info().type)) {}

RgbImage VolumeRenderer::render(const TransferFunction& tf, const RenderSettings& settings, const View& view) {
    validate(settings);
    ClRuntime& runtime = volume_->runtime();
    const Volume& vol = volume_->volume();
    const ViewGeometry g = make_render_geometry(vol, view, settings);
    const auto [lo, hi] = volume_->value_range(settings.range);
    const RenderTable table = make_render_table(tf, settings, lo, hi);
    const int entries = settings.tf_entries;

    std::vector<cl_float4> colors(entries);
    for (int i = 0; i < entries; ++i)
        colors[i] = {{static_cast<float>(table.rgb[i][0]), static_cast<float>(table.rgb[i][1]),
                      static_cast<float>(table.rgb[i][2]), 0.0f}};
    std::vector<double> pairs_double(2 * table.alpha.size());
    for (std::size_t i = 0; i < table.alpha.size(); ++i) {
        pairs_double[2 * i] = table.alpha[i];
        pairs_double[2 * i + 1] = table.transparency[i];
    }
    const std::vector<float> pairs_float(pairs_double.begin(), pairs_double.end());
    const std::size_t pixels = static_cast<std::size_t>(g.width) * g.height;

    VhRenderLaunch launch{};
    for (int a = 0; a < 3; ++a) launch.grid.dims[a] = static_cast<vh_int>(vol.dims[a]);
    launch.grid.value_lo = static_cast<float>(lo);
    launch.grid.value_span = static_cast<float>(hi - lo);
    launch.grid.width = g.width;
    launch.grid.height = g.height;
    launch.grid.samples = g.samples_per_ray;
    launch.grid.entries = entries;
    copy4(launch.background, settings.background[0], settings.background[1], settings.background[2], 0.0);
    copy4(launch.inv_spacing, 1.0 / vol.spacing[0], 1.0 / vol.spacing[1], 1.0 / vol.spacing[2], 0.0);
    copy4(launch.light, -g.direction.x, -g.direction.y, -g.direction.z, 0.0);
    const ShadingParams& sp = settings.shading_params;
    copy4(launch.shading, sp.ambient, sp.diffuse, sp.specular, sp.shininess);
    launch.shading_on = settings.shading ? 1 : 0;
    launch.alpha_rows = table.rows;

    const cl::Program program =
        runtime.program("volume_renderer.cl", render_build_options(vol, settings.interpolation, double_precision_));
    const cl::Buffer color_buffer = input_buffer(runtime, colors, "render colours");
    const cl::Buffer alpha_buffer = double_precision_ ? input_buffer(runtime, pairs_double, "render opacities")
                                                      : input_buffer(runtime, pairs_float, "render opacities");
    const cl::Buffer view_buffer = input_value(runtime, kernel_view(g, vol, 0), "view");
    const cl::Buffer out_buffer = output_buffer(runtime, pixels * 3 * sizeof(float), "image");
    RgbImage image(g.width, g.height);
    KernelLaunch kernel(runtime, program, "render_image");
    kernel.args(volume_->buffer(), color_buffer, alpha_buffer, view_buffer, launch, out_buffer);
    // Rows in chunks (KernelConfig::chunk_samples): each pixel is written by one chunk, so the image is that of one
    // launch, and progress and interrupts land between chunks.
    kernel_ms_ = 0.0;
    const auto height = static_cast<std::uint64_t>(g.height);
    if (progress_) progress_->advance(0, height);
    for (const LaunchChunk& chunk :
         launch_chunks(config_, g.width, g.height, g.samples_per_ray, 1, config_.image_group)) {
        kernel_ms_ += kernel.run(image_chunk_range(config_, g.width, g.height, chunk));
        if (progress_) progress_->advance(static_cast<std::uint64_t>(chunk.first_row + chunk.rows), height);
    }
    read_buffer(runtime, out_buffer, image.data().data(), pixels * 3 * sizeof(float), "image");
    return image;
}

}  // namespace vh

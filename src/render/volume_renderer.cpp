// Host side of the render kernel: ray grid in double, colour/opacity tables, one launch per image.
#include "render/volume_renderer.hpp"

#include <chrono>

#include "cl/device_memory.hpp"
#include "cl/kernel_config.hpp"
#include "render/kernel_view.hpp"
#include "vh_types.h"

namespace vh {

VolumeRenderer::VolumeRenderer(ClRuntime& runtime, const Volume& volume, bool double_precision)
    : runtime_(runtime), volume_(volume), double_precision_(double_precision && runtime.info().fp64),
      min_max_(volume.min_max()) {
    check_device_memory(runtime_, "the volume " + volume_.path, volume_.data.size(), volume_.data.size());
    cl_call(runtime_, "clCreateBuffer(volume)", [&] {
        volume_buffer_ = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, volume_.data.size(),
                                    const_cast<std::byte*>(volume_.data.data()));
    });
}

RgbImage VolumeRenderer::render(const TransferFunction& tf, const RenderSettings& settings, const View& view) {
    validate(settings);
    const ViewGeometry g = make_render_geometry(volume_, view, settings);
    const auto [lo, hi] = settings.range ? *settings.range : min_max_;
    const RenderTable table = make_render_table(tf, settings, lo, hi);
    const int entries = settings.tf_entries;

    VhView vp = kernel_view(g, volume_, 0);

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
    const void* pairs = double_precision_ ? static_cast<const void*>(pairs_double.data())
                                          : static_cast<const void*>(pairs_float.data());
    const std::size_t pairs_bytes = pairs_double.size() * (double_precision_ ? sizeof(double) : sizeof(float));
    const std::size_t pixels = static_cast<std::size_t>(g.width) * g.height;

    cl::Program program = runtime_.program(
        "render.cl", sampling_build_options(volume_, settings.interpolation, double_precision_));
    RgbImage image(g.width, g.height);
    const auto t0 = std::chrono::steady_clock::now();
    cl_call(runtime_, "render_image", [&] {
        cl::Buffer color_buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                colors.size() * sizeof(cl_float4), colors.data());
        cl::Buffer alpha_buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, pairs_bytes,
                                const_cast<void*>(pairs));
        cl::Buffer view_buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, sizeof(VhView), &vp);
        cl::Buffer out_buffer(runtime_.context(), CL_MEM_WRITE_ONLY, pixels * 3 * sizeof(float));
        cl::Kernel kernel(program, "render_image");
        const cl_int4 dims{{static_cast<cl_int>(volume_.dims[0]), static_cast<cl_int>(volume_.dims[1]),
                            static_cast<cl_int>(volume_.dims[2]), 0}};
        const cl_int4 grid{{g.width, g.height, g.samples_per_ray, entries}};
        const cl_float4 background{{static_cast<float>(settings.background[0]),
                                    static_cast<float>(settings.background[1]),
                                    static_cast<float>(settings.background[2]), 0.0f}};
        const cl_float4 inv_spacing{{static_cast<float>(1.0 / volume_.spacing[0]),
                                     static_cast<float>(1.0 / volume_.spacing[1]),
                                     static_cast<float>(1.0 / volume_.spacing[2]), 0.0f}};
        const cl_float4 light{{static_cast<float>(-g.direction.x), static_cast<float>(-g.direction.y),
                               static_cast<float>(-g.direction.z), 0.0f}};
        const ShadingParams& sp = settings.shading_params;
        const cl_float4 shading{{static_cast<float>(sp.ambient), static_cast<float>(sp.diffuse),
                                 static_cast<float>(sp.specular), static_cast<float>(sp.shininess)}};
        int arg = 0;
        kernel.setArg(arg++, volume_buffer_);
        kernel.setArg(arg++, color_buffer);
        kernel.setArg(arg++, alpha_buffer);
        kernel.setArg(arg++, view_buffer);
        kernel.setArg(arg++, dims);
        kernel.setArg(arg++, static_cast<cl_float>(lo));
        kernel.setArg(arg++, static_cast<cl_float>(hi - lo));
        kernel.setArg(arg++, grid);
        kernel.setArg(arg++, background);
        kernel.setArg(arg++, inv_spacing);
        kernel.setArg(arg++, light);
        kernel.setArg(arg++, shading);
        kernel.setArg(arg++, static_cast<cl_int>(settings.shading ? 1 : 0));
        kernel.setArg(arg++, static_cast<cl_int>(table.rows));
        kernel.setArg(arg++, out_buffer);
        const cl::NDRange global(round_up(g.width, 8), round_up(g.height, 8));
        runtime_.queue().enqueueNDRangeKernel(kernel, cl::NullRange, global, cl::NDRange(8, 8));
        runtime_.queue().enqueueReadBuffer(out_buffer, CL_TRUE, 0, pixels * 3 * sizeof(float), image.data().data());
    });
    kernel_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return image;
}

}  // namespace vh

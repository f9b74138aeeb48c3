// The OpenCL volume renderer (kernels/render.cl): uploads the volume once, renders any number of images.
#pragma once
#include "cl/cl_runtime.hpp"
#include "image/image.hpp"
#include "render/render_settings.hpp"

namespace vh {

class VolumeRenderer {
public:
    // `double_positions` uses double ray positions and compositing when the device has fp64 (as the histograms do).
    VolumeRenderer(ClRuntime& runtime, const Volume& volume, bool double_precision = true);

    // Same image as cpu_render (to float rounding): rows from the top, +v up.
    RgbImage render(const TransferFunction& tf, const RenderSettings& settings, const View& view);
    double last_kernel_ms() const { return kernel_ms_; }

private:
    ClRuntime& runtime_;
    const Volume& volume_;
    bool double_precision_;
    cl::Buffer volume_buffer_;
    std::pair<double, double> min_max_;
    double kernel_ms_ = 0.0;
};

}  // namespace vh

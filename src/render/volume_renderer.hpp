// The OpenCL volume renderer, host side of kernels/volume_renderer.cl: renders any number of images of one device
// volume.
#pragma once
#include <memory>
#include <optional>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "core/progress.hpp"
#include "image/image.hpp"
#include "render/device_volume.hpp"
#include "render/render_settings.hpp"

namespace vh {

class VolumeRenderer {
public:
    // `double_precision` uses double ray positions and compositing when the device has fp64 (as the histograms do).
    // This one uploads `volume` itself.
    VolumeRenderer(ClRuntime& runtime, const Volume& volume, bool double_precision = true);
    // Shares a volume already on the device (e.g. HistogramEngine::device_volume()). Without a config, the one
    // device_kernel_config gives (its image_group and chunk_samples are used).
    explicit VolumeRenderer(std::shared_ptr<const DeviceVolume> volume, bool double_precision = true,
                            std::optional<KernelConfig> config = std::nullopt);

    // Same image as cpu_render (to float rounding): rows from the top, +v up.
    RgbImage render(const TransferFunction& tf, const RenderSettings& settings, const View& view);
    double last_kernel_ms() const { return kernel_ms_; }
    // Where render reports image rows done after each launch chunk (null: nowhere); not owned.
    void set_progress(ProgressSink* sink) { progress_ = sink; }

private:
    std::shared_ptr<const DeviceVolume> volume_;
    bool double_precision_;
    KernelConfig config_;
    double kernel_ms_ = 0.0;
    ProgressSink* progress_ = nullptr;
};

}  // namespace vh

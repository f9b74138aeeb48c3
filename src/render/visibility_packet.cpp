// The visibility_histogram_packet launch of kernels/visibility_packet.cl.
#include "render/visibility_packet.hpp"

#include <string>

#include "cl/kernel_launch.hpp"
#include "core/error.hpp"

namespace vh {

namespace {

void check_packet_shape(const KernelConfig& config) {
    const int w = config.packet_width;
    const bool lanes_ok = w == 1 || w == 2 || w == 4 || w == 8 || w == 16;
    if (!lanes_ok || config.packet_tile_width <= 0 || config.packet_tile_height <= 0 ||
        config.packet_tile_width % w != 0 || config.packet_tile_height % (16 / w) != 0)
        throw UsageError("kernel configuration: a packet tile of " + std::to_string(config.packet_tile_width) + "x" +
                         std::to_string(config.packet_tile_height) + " rays is not a whole number of " +
                         std::to_string(w) + "-wide packets of 16 rays");
}

}  // namespace

double run_visibility_packet(const DeviceVolume& volume, const KernelConfig& config, Interpolation interpolation,
                             const VhLaunch& launch, std::size_t views, const VisibilityBuffers& buffers) {
    check_packet_shape(config);
    ClRuntime& runtime = volume.runtime();
    const std::size_t bins = static_cast<std::size_t>(launch.bins);
    const cl::Program program = runtime.program(
        "visibility_packet.cl", visibility_packet_build_options(volume.volume(), interpolation, config));
    return KernelLaunch(runtime, program, "visibility_histogram_packet")
        .args(volume.buffer(), buffers.tf, buffers.class_table, buffers.views, launch, buffers.sums, buffers.counts,
              buffers.extras, LocalMemory{page_padded(bins * sizeof(cl_ulong))},
              LocalMemory{page_padded(bins * sizeof(cl_uint))},
              LocalMemory{page_padded(VH_EXTRA_COUNT * sizeof(cl_ulong))})
        .run(visibility_packet_range(config, launch.width, launch.height, views));
}

}  // namespace vh

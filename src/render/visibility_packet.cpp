// The visibility_histogram_packet launch of kernels/visibility_packet.cl.
#include "render/visibility_packet.hpp"

#include <string>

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

cl::Program visibility_packet_program(const DeviceVolume& volume, const KernelConfig& config,
                                      Interpolation interpolation, bool gate) {
    check_packet_shape(config);
    return volume.runtime().program("visibility_packet.cl",
                                    visibility_packet_build_options(volume.volume(), interpolation, config) +
                                        (gate ? " -DVH_GATE=1 -DVH_BRICK=" + std::to_string(config.brick_size) : ""));
}

bool packet_gate_needs_share(const KernelConfig& config) {
    return config.packet_gate_min_clear > 0.0 && config.packet_gate_min_clear <= 1.0;
}

bool uses_packet_gate(const KernelConfig& config, double clear_share) {
    return config.packet_gate_min_clear <= 1.0 && clear_share >= config.packet_gate_min_clear;
}

}  // namespace vh

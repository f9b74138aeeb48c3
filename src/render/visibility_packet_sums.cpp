// The visibility_histogram_packet_sums launch of kernels/visibility_packet_sums.cl.
#include "render/visibility_packet_sums.hpp"

#include <string>

#include "render/visibility_packet.hpp"

namespace vh {

bool uses_packet_sums_kernel(const Volume& volume, const KernelConfig& config) {
    return uses_packet_kernel(volume, config);
}

cl::Program visibility_packet_sums_program(const DeviceVolume& volume, const KernelConfig& config,
                                           Interpolation interpolation) {
    // The counting march of the first TF built the packet program with the same configuration (cached), and its
    // builder checks the packet shape: one place for that rule.
    visibility_packet_program(volume, config, interpolation);
    return volume.runtime().program("visibility_packet_sums.cl",
                                    visibility_packet_build_options(volume.volume(), interpolation, config) +
                                        " -DVH_BRICK=" + std::to_string(config.brick_size));
}

}  // namespace vh

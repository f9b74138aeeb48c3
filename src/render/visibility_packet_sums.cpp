// The visibility_histogram_packet_sums launch of kernels/visibility_packet_sums.cl.
#include "render/visibility_packet_sums.hpp"

#include <string>

#include "cl/kernel_launch.hpp"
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

cl::Buffer brick_clear_reach(ClRuntime& runtime, const cl::Program& program, const cl::Buffer& codes,
                             const BrickGrid& grid, std::size_t rows) {
    const std::uint64_t bricks = grid.brick_total();
    const std::size_t bytes = bricks * rows * sizeof(cl_int);
    cl::Buffer ping = output_buffer(runtime, bytes, "brick clear reach");
    cl::Buffer pong = output_buffer(runtime, bytes, "brick clear reach");
    LaunchRange range;
    range.dimensions = 2;
    constexpr std::size_t group = 64;  // bricks per work-group (the kernel skips the padding)
    range.global = {(static_cast<std::size_t>(bricks) + group - 1) / group * group, rows, 1};
    range.local = {group, 1, 1};
    KernelLaunch pass(runtime, program, "brick_clear_reach");
    const cl::Buffer* from = &codes;
    cl::Buffer* to = &ping;
    for (cl_int axis = 0; axis < 3; ++axis) {  // x from the codes, then y, then z: ping, pong, ping
        pass.args(*from, axis, static_cast<cl_int>(grid.bricks[0]), static_cast<cl_int>(grid.bricks[1]),
                  static_cast<cl_int>(grid.bricks[2]), static_cast<cl_int>(bricks), *to)
            .run(range);
        from = to;
        to = to == &ping ? &pong : &ping;
    }
    return *from;
}

}  // namespace vh

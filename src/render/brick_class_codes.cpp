// The brick_class_codes launch (kernels/vh_brick_march.h) and the clear share of its codes.
#include "render/brick_class_codes.hpp"

#include <algorithm>

#include "cl/device_memory.hpp"
#include "cl/kernel_launch.hpp"
#include "vh_brick_codes.h"

namespace vh {

cl::Buffer brick_class_codes(ClRuntime& runtime, const cl::Program& program, const BrickGrid& grid,
                             const cl::Buffer& class_buffer, const VhLaunch& launch,
                             const std::vector<std::int32_t>& alpha_prefix) {
    const std::uint64_t bricks = grid.brick_total();
    const std::size_t rows = alpha_prefix.size() / static_cast<std::size_t>(launch.entries + 1);
    const cl::Buffer prefix = input_buffer(runtime, alpha_prefix, "alpha prefix");
    const cl::Buffer codes = zeroed_buffer(runtime, bricks * rows * sizeof(cl_int), "brick class codes");
    LaunchRange range;
    range.dimensions = 2;
    constexpr std::size_t group = 64;  // bricks per work-group (the kernel skips the padding)
    range.global = {(static_cast<std::size_t>(bricks) + group - 1) / group * group, rows, 1};
    range.local = {group, 1, 1};
    KernelLaunch(runtime, program, "brick_class_codes")
        .args(grid.min_max, class_buffer, launch, prefix, static_cast<cl_int>(bricks), codes)
        .run(range);
    return codes;
}

double clear_share(ClRuntime& runtime, const cl::Buffer& codes, std::uint64_t count) {
    const std::vector<std::int32_t> values = read_buffer<std::int32_t>(runtime, codes, count, "brick class codes");
    const auto clear =
        std::count_if(values.begin(), values.end(), [](std::int32_t c) { return (c & VH_BRICK_CLEAR) != 0; });
    return values.empty() ? 0.0 : static_cast<double>(clear) / static_cast<double>(values.size());
}

}  // namespace vh

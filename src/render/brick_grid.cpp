// The min/max brick grid: the brick_min_max launch of kernels/brick_grid.cl and its CPU reference.
#include "render/brick_grid.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

#include "cl/kernel_config.hpp"
#include "cl/kernel_launch.hpp"
#include "core/error.hpp"

namespace vh {

std::array<int, 3> brick_counts(const std::array<std::int64_t, 3>& dims, int brick) {
    std::array<int, 3> out{};
    for (int a = 0; a < 3; ++a) {
        const std::int64_t cells = std::max<std::int64_t>(dims[a] - 1, 1);
        out[a] = static_cast<int>((cells + brick - 1) / brick);
    }
    return out;
}

BrickGrid build_brick_grid(ClRuntime& runtime, const Volume& volume, const cl::Buffer& volume_buffer, int brick) {
    if (brick < 1 || (brick & (brick - 1)) != 0)
        throw UsageError("brick size " + std::to_string(brick) + " is not a power of two");
    BrickGrid grid;
    grid.brick = brick;
    grid.bricks = brick_counts(volume.dims, brick);
    const auto t0 = std::chrono::steady_clock::now();
    grid.min_max = output_buffer(runtime, grid.bytes(), "brick grid");
    const cl::Program program =
        runtime.program("brick_grid.cl", sampling_build_options(volume, Interpolation::Trilinear, false) +
                                             " -DVH_BRICK=" + std::to_string(brick));
    const cl_int4 dims{{static_cast<cl_int>(volume.dims[0]), static_cast<cl_int>(volume.dims[1]),
                        static_cast<cl_int>(volume.dims[2]), 0}};
    const cl_int4 bricks{{grid.bricks[0], grid.bricks[1], grid.bricks[2], 0}};
    LaunchRange range;
    range.dimensions = 3;
    for (int a = 0; a < 3; ++a) range.global[a] = static_cast<std::size_t>(grid.bricks[a]);
    KernelLaunch(runtime, program, "brick_min_max").args(volume_buffer, dims, bricks, grid.min_max).run(range);
    grid.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return grid;
}

std::vector<float> read_brick_grid(ClRuntime& runtime, const BrickGrid& grid) {
    return read_buffer<float>(runtime, grid.min_max, 2 * grid.brick_total(), "brick grid");
}

std::vector<float> brick_grid_reference(const Volume& volume, int brick) {
    const std::array<int, 3> bricks = brick_counts(volume.dims, brick);
    std::vector<float> out;
    out.reserve(2 * static_cast<std::size_t>(bricks[0]) * bricks[1] * bricks[2]);
    for (int bz = 0; bz < bricks[2]; ++bz)
        for (int by = 0; by < bricks[1]; ++by)
            for (int bx = 0; bx < bricks[0]; ++bx) {
                const std::array<int, 3> j{bx, by, bz};
                std::array<std::int64_t, 3> lo{}, hi{};
                for (int a = 0; a < 3; ++a) {
                    lo[a] = static_cast<std::int64_t>(j[a]) * brick;
                    hi[a] = std::min<std::int64_t>(lo[a] + brick, volume.dims[a] - 1);
                }
                double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
                for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
                    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
                        for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
                            const double v = volume.value(x, y, z);
                            lowest = std::min(lowest, v);
                            highest = std::max(highest, v);
                        }
                out.push_back(static_cast<float>(lowest));
                out.push_back(static_cast<float>(highest));
            }
    return out;
}

}  // namespace vh

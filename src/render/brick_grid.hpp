// The min/max brick grid of a volume (kernels/brick_grid.cl): built once per volume on the device and shared by the
// marching kernels, which skip sampling or compositing where a brick's value range allows (docs/semantics.md,
// "Adaptive marching"); a plain CPU reference beside it.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "core/volume.hpp"

namespace vh {

// Bricks per axis for bricks of `brick` cells: ceil(max(n - 1, 1) / brick). Brick j covers the cells
// [j*brick, (j+1)*brick) of continuous voxel coordinates, the first and the last extended to the box faces.
std::array<int, 3> brick_counts(const std::array<std::int64_t, 3>& dims, int brick);

// (min, max) of the voxels j*brick .. min((j+1)*brick, n-1) per axis, per brick x fastest: every voxel a trilinear
// (the cell block plus its +1 layer, clamp-to-edge) or nearest sample inside the brick can read.
struct BrickGrid {
    int brick = 8;
    std::array<int, 3> bricks{0, 0, 0};
    cl::Buffer min_max;  // float2 per brick
    double build_ms = 0.0;

    std::uint64_t brick_total() const {
        return static_cast<std::uint64_t>(bricks[0]) * bricks[1] * bricks[2];
    }
    std::uint64_t bytes() const { return brick_total() * 2 * sizeof(float); }
};

// Builds the grid on the device from the volume already there (one work-item per brick).
BrickGrid build_brick_grid(ClRuntime& runtime, const Volume& volume, const cl::Buffer& volume_buffer, int brick);

// The grid read back: 2 floats (min, max) per brick.
std::vector<float> read_brick_grid(ClRuntime& runtime, const BrickGrid& grid);

// The same grid computed on the host (the test oracle).
std::vector<float> brick_grid_reference(const Volume& volume, int brick);

}  // namespace vh

// The class codes of a brick grid for a TF (kernel brick_class_codes, kernels/vh_brick_march.h): what every
// adaptive march reads per brick visit, made once per launch from the grid, the value table and the alpha prefix.
#pragma once
#include <cstdint>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "render/brick_grid.hpp"
#include "vh_types.h"

namespace vh {

// The class code of every brick of `grid` for every row of `alpha_prefix` (alpha_prefix_table, render/
// visibility.hpp: entries + 1 ints per row), rows x bricks ints; `program` is any program built with VH_ADAPTIVE=1
// that includes vh_brick_march.h (visibility.cl, slab_visibility.cl) with the options of the march that reads them.
cl::Buffer brick_class_codes(ClRuntime& runtime, const cl::Program& program, const BrickGrid& grid,
                             const cl::Buffer& class_buffer, const VhLaunch& launch,
                             const std::vector<std::int32_t>& alpha_prefix);

// The share of `count` class codes that are clear for the TF (VH_BRICK_CLEAR).
double clear_share(ClRuntime& runtime, const cl::Buffer& codes, std::uint64_t count);

}  // namespace vh

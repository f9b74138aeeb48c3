// Host side of kernels/visibility_packet_sums.cl: the CPU packet variant of the sums-only march (counts cached,
// render/count_cache.hpp), launched by run_visibility_histogram with visibility_histogram's arguments where
// uses_packet_sums_kernel selects it; same sums, ray opacity and terminated rays bitwise as the full march.
#pragma once
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "render/brick_grid.hpp"
#include "render/device_volume.hpp"

namespace vh {

// The sums-only march runs in packets where the counting march runs in packets (uses_packet_kernel of the
// configuration as it stands: not with --march adaptive, whose sums-only march is visibility.cl's).
bool uses_packet_sums_kernel(const Volume& volume, const KernelConfig& config);

// The program of visibility_histogram_packet_sums (built once, cached by the runtime). Throws UsageError when the
// configuration's packet shape is not a whole number of 16-lane packets.
cl::Program visibility_packet_sums_program(const DeviceVolume& volume, const KernelConfig& config,
                                           Interpolation interpolation);

// Per TF row, the max-norm distance in bricks from each brick to the nearest brick that is not clear (capped; kernel
// brick_clear_reach of visibility_packet_sums.cl, three separable passes over the class codes `codes` of `rows`
// rows): how far a ray with no run may skip through clear bricks.
cl::Buffer brick_clear_reach(ClRuntime& runtime, const cl::Program& program, const cl::Buffer& codes,
                             const BrickGrid& grid, std::size_t rows);

}  // namespace vh

// Host side of kernels/visibility_packet.cl: the CPU packet variant of visibility_histogram (same arguments, same
// histograms bitwise), launched by run_visibility_histogram (in the same chunks) where uses_packet_kernel selects it.
#pragma once
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "render/device_volume.hpp"
#include "vh_types.h"

namespace vh {

// The program of visibility_histogram_packet for this volume and configuration (built once, cached by the runtime).
// Throws UsageError when the configuration's packet shape is not a whole number of 16-lane packets.
cl::Program visibility_packet_program(const DeviceVolume& volume, const KernelConfig& config,
                                      Interpolation interpolation);

}  // namespace vh

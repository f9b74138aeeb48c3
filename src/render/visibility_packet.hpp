// Host side of kernels/visibility_packet.cl: the CPU packet variant of visibility_histogram (same arguments, same
// histograms bitwise), launched by run_visibility_histogram (in the same chunks) where uses_packet_kernel selects it.
#pragma once
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "render/device_volume.hpp"
#include "vh_types.h"

namespace vh {

// The program of visibility_histogram_packet for this volume and configuration (built once, cached by the runtime);
// with `gate`, the march that skips the TF lookups where no lane can change the sums (VH_GATE: the kernel takes the
// brick class codes after out_extra, as visibility.cl's). Throws UsageError when the configuration's packet shape is
// not a whole number of 16-lane packets.
cl::Program visibility_packet_program(const DeviceVolume& volume, const KernelConfig& config,
                                      Interpolation interpolation, bool gate = false);

// Whether the packet full march runs with the gate, given the share of the bricks clear for the TF
// (KernelConfig::packet_gate_min_clear; where that is 0 the share is not needed and not read).
bool uses_packet_gate(const KernelConfig& config, double clear_share);
bool packet_gate_needs_share(const KernelConfig& config);

}  // namespace vh

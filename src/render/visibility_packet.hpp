// Host side of kernels/visibility_packet.cl: the CPU packet variant of visibility_histogram (same arguments, same
// histograms bitwise), launched by run_visibility_histogram where uses_packet_kernel selects it.
#pragma once
#include <cstddef>

#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "render/device_volume.hpp"
#include "vh_types.h"

namespace vh {

// Buffers of one visibility_histogram launch (as visibility.cl's kernel takes them).
struct VisibilityBuffers {
    const cl::Buffer& tf;
    const cl::Buffer& class_table;
    const cl::Buffer& views;
    const cl::Buffer& sums;
    const cl::Buffer& counts;
    const cl::Buffer& extras;
};

// Runs visibility_histogram_packet over `views` views; returns the kernel's milliseconds. Throws UsageError when the
// configuration's packet shape is not a whole number of 16-lane packets.
double run_visibility_packet(const DeviceVolume& volume, const KernelConfig& config, Interpolation interpolation,
                             const VhLaunch& launch, std::size_t views, const VisibilityBuffers& buffers);

}  // namespace vh

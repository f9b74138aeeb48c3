// The one host-side struct holding every tuning knob of the kernels; build options are derived from it.
#pragma once
#include <string>

#include "io/volume.hpp"
#include "render/histogram_types.hpp"

namespace vh {

struct KernelConfig {
    int group_width = 8;   // rays per work-group along the image's a axis
    int group_height = 8;  // and along b; the result does not depend on either (integer accumulation)
    // Transmittance and visibility in double (when the device has cl_khr_fp64); float otherwise or when off.
    bool double_accumulation = true;
    // The most fraction bits of the 64-bit fixed-point accumulators; fewer are used when a view has many rays.
    int max_fixed_bits = 48;
};

// OpenCL C type name holding one voxel of `type`.
std::string opencl_voxel_type(VoxelType type);

// Build options for visibility.cl; only values that are fixed per volume and configuration go in, so PoCL's
// on-disk program cache stays warm across runs.
std::string visibility_build_options(VoxelType type, Interpolation interpolation, bool double_accumulation,
                                     bool wide_index);

}  // namespace vh

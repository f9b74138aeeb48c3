// The one host-side struct holding every tuning knob of the kernels; build options are derived from it.
#pragma once
#include <string>

#include "io/volume.hpp"
#include "render/histogram_types.hpp"

namespace vh {

struct KernelConfig {
    // Work-items per work-group along the image's a and b axes, and rays per work-item (a tile). On CPU devices one
    // work-item per group marching a tile avoids local atomics; GPUs want many items of one ray each. The result
    // does not depend on any of these (integer accumulation).
    int group_width = 8;
    int group_height = 8;
    int tile_width = 1;
    int tile_height = 1;
    // Transmittance and visibility in double (when the device has cl_khr_fp64); float otherwise or when off.
    bool double_accumulation = true;
    // Nearest sampling of integer voxels classifies through a table of (entry, bin) per voxel value.
    bool class_table = true;
    // The most fraction bits of the 64-bit fixed-point accumulators; fewer are used when a view has many rays.
    int max_fixed_bits = 48;
};

// Whether a launch with these settings classifies through the value table (VH_CLASS_LUT).
bool uses_class_table(VoxelType type, Interpolation interpolation, const KernelConfig& config);

// OpenCL C type name holding one voxel of `type`.
std::string opencl_voxel_type(VoxelType type);

// Build options for visibility.cl; only values that are fixed per volume and configuration go in, so PoCL's
// on-disk program cache stays warm across runs. 64-bit voxel indices are chosen for volumes of 2^31 voxels or more.
std::string visibility_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);
// The sampling options alone (voxel type, interpolation, precision, index width) of vh_sampling.h, for the kernels
// without tiles (population, render, slice counts).
std::string sampling_build_options(const Volume& volume, Interpolation interpolation, bool double_precision);

// The configuration suited to a device type ("CPU", "GPU", ... as DeviceInfo::type).
KernelConfig default_kernel_config(const std::string& device_type);

}  // namespace vh

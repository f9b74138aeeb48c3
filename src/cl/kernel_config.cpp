// Build options of the kernels from the host configuration.
#include "cl/kernel_config.hpp"

namespace vh {

std::string opencl_voxel_type(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8: return "uchar";
        case VoxelType::UInt16: return "ushort";
        case VoxelType::Int16: return "short";
        case VoxelType::Float32: return "float";
    }
    return "uchar";
}

std::string visibility_build_options(VoxelType type, Interpolation interpolation, bool double_accumulation,
                                     bool wide_index) {
    return "-cl-std=CL1.2 -cl-fp32-correctly-rounded-divide-sqrt -DVOXEL_T=" + opencl_voxel_type(type) +
           " -DVH_NEAREST=" + (interpolation == Interpolation::Nearest ? "1" : "0") +
           " -DVH_DOUBLE=" + (double_accumulation ? "1" : "0") + " -DVH_INDEX_T=" + (wide_index ? "long" : "int");
}

bool uses_class_table(VoxelType type, Interpolation interpolation, const KernelConfig& config) {
    return config.class_table && interpolation == Interpolation::Nearest && type != VoxelType::Float32;
}

std::string visibility_build_options(VoxelType type, Interpolation interpolation, const KernelConfig& config,
                                     bool wide_index) {
    const bool shared_local = config.group_width * config.group_height > 1;
    const bool table = uses_class_table(type, interpolation, config);
    return visibility_build_options(type, interpolation, config.double_accumulation, wide_index) +
           " -DVH_CLASS_LUT=" + (table ? "1" : "0") + " -DVH_LUT_OFFSET=" + (type == VoxelType::Int16 ? "32768" : "0") +
           " -DVH_TILE_W=" + std::to_string(config.tile_width) + " -DVH_TILE_H=" + std::to_string(config.tile_height) +
           " -DVH_SHARED_LOCAL=" + (shared_local ? "1" : "0");
}

KernelConfig default_kernel_config(const std::string& device_type) {
    KernelConfig config;
    if (device_type == "CPU") {
        config.group_width = config.group_height = 1;
        config.tile_width = config.tile_height = 8;
    }
    return config;
}

}  // namespace vh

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

std::string sampling_build_options(const Volume& volume, Interpolation interpolation, bool double_precision) {
    const bool wide_index = volume.voxel_count() >= (std::int64_t{1} << 31);
    return "-cl-std=CL1.2 -cl-fp32-correctly-rounded-divide-sqrt -DVOXEL_T=" + opencl_voxel_type(volume.type) +
           " -DVH_NEAREST=" + (interpolation == Interpolation::Nearest ? "1" : "0") +
           " -DVH_DOUBLE=" + (double_precision ? "1" : "0") + " -DVH_INDEX_T=" + (wide_index ? "long" : "int");
}

bool uses_class_table(VoxelType type, Interpolation interpolation, const KernelConfig& config) {
    return config.class_table && interpolation == Interpolation::Nearest && type != VoxelType::Float32;
}

std::string visibility_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config) {
    const bool shared_local = config.group_width * config.group_height > 1;
    const bool table = uses_class_table(volume.type, interpolation, config);
    return sampling_build_options(volume, interpolation, config.double_accumulation) +
           " -DVH_CLASS_LUT=" + (table ? "1" : "0") +
           " -DVH_LUT_OFFSET=" + (volume.type == VoxelType::Int16 ? "32768" : "0") +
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

// The in-memory scalar volume: dims, spacing, voxel type and host-endian voxel bytes.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/voxel_buffer.hpp"

namespace vh {

enum class VoxelType { UInt8, UInt16, Int16, Float32 };

std::size_t voxel_size(VoxelType type);
std::string to_string(VoxelType type);
// Accepts "uint8", "uint16", "int16", "float32" (and NRRD/MetaImage/common spellings); throws UsageError.
VoxelType parse_voxel_type(const std::string& name);

// Voxels are stored x fastest, then y, then z, in host byte order.
struct Volume {
    std::string path;                      // where it was read from (for messages and JSON)
    std::array<std::int64_t, 3> dims{0, 0, 0};
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    VoxelType type = VoxelType::UInt8;
    VoxelBuffer data;                      // dims product * voxel_size(type) bytes, owned or borrowed
    std::string format;                    // the format recognised, e.g. "NIfTI-1 (gzip)" (for `info` and messages)
    std::vector<std::string> details;      // what the reader found or did (stored type, scaling, orientation)
    std::vector<std::string> warnings;     // one-line warnings the CLI prints to stderr

    std::int64_t voxel_count() const { return dims[0] * dims[1] * dims[2]; }
    double value(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return value_at(i + dims[0] * (j + dims[1] * k));
    }
    double value_at(std::int64_t linear_index) const;
    // Minimum and maximum voxel value (the default value range, docs/semantics.md).
    std::pair<double, double> min_max() const;
};

// Checks dims, spacing and data size; for float32 rejects NaN/Inf. Throws InputError naming `volume.path`.
void validate(const Volume& volume);

}  // namespace vh

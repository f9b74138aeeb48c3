// Entry point for reading volumes: dispatches on the file extension to the NRRD, MetaImage, NIfTI or raw reader.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "io/volume.hpp"

namespace vh {

// What a headerless raw file needs (CLI: --dims/--type/--spacing/--endian).
struct RawLayout {
    std::array<std::int64_t, 3> dims{0, 0, 0};
    VoxelType type = VoxelType::UInt8;
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    bool big_endian = false;
    std::uint64_t byte_skip = 0;
};

// Largest volume we agree to allocate (bytes); larger headers are rejected as absurd rather than attempted.
inline constexpr std::uint64_t kMaxVolumeBytes = std::uint64_t{16} << 30;

// .nrrd/.nhdr, .mhd/.mha, .nii/.nii.gz; any other path needs `raw`. Throws InputError naming the file.
Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw = std::nullopt);

}  // namespace vh

// Entry point for reading volumes: the table of formats, dispatch on the file suffix, and raw data.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/volume.hpp"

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

// One row of the format table (volume_reader.cpp): the format's name, the file-name suffixes it claims (lower
// case), and its reader. A new format is its reader's two files and one row of the table.
struct VolumeFormat {
    const char* name;
    std::vector<std::string> suffixes;
    Volume (*read)(const std::string& path);
};
const std::vector<VolumeFormat>& volume_formats();
// The suffixes of every format, e.g. ".nrrd/.nhdr, .mhd/.mha, .nii/.nii.gz" with (", ", "/"), for help and errors.
std::string volume_suffixes(const std::string& between_formats, const std::string& between_suffixes);

// A file of one of volume_formats() (by its suffix, in any case); any other path needs `raw`. Throws InputError
// naming the file.
Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw = std::nullopt);

}  // namespace vh

// Entry point for reading volumes: dispatches on the file name or content to the format's reader (or raw).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "io/read_options.hpp"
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

// By name: .nrrd/.nhdr, .mhd/.mha, .nii/.nii.gz, .hdr/.img, .vti, .vtk, .dcm or a folder (DICOM); else by content.
// Throws InputError naming the file ("unknown volume format" lists what is supported).
Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw = std::nullopt);
// The same with the choices of multi-volume files (DICOM series, VTK array, 4D volume index).
Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw, const ReadOptions& options);
// One line naming the supported formats (for messages and help).
const char* supported_volume_formats();

}  // namespace vh

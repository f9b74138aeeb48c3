// Helpers shared by the test executables: synthetic volumes, temp files, data paths.
#pragma once
#include <filesystem>
#include <string>

#include "core/volume.hpp"

namespace vh::test {

// ../shared/data relative to the project (the datasets of MANIFEST.md).
std::filesystem::path shared_data(const std::string& relative);
// The project root (for data/, kernels/, the built CLI).
std::filesystem::path project_dir();
// A fresh empty directory under the system temp dir, unique per call.
std::filesystem::path temp_dir(const std::string& tag);
void write_file(const std::filesystem::path& path, const std::string& bytes);

// A uint8 volume of dims n with every voxel = value (spacing s).
Volume constant_volume(std::array<std::int64_t, 3> dims, double value, std::array<double, 3> spacing = {1, 1, 1});

}  // namespace vh::test

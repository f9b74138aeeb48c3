// Helpers shared by the test executables: synthetic volumes, temp files, data paths.
#pragma once
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/volume.hpp"

namespace vh::test {

// The larger datasets (MANIFEST.md of the data folder): $VISHIST_DATA, by default ../shared/data beside the project.
std::filesystem::path shared_data(const std::string& relative);
// Whether that folder exists. Tests that read it have a suite name starting with "Datasets" (CTest label
// `datasets`, see tests/CMakeLists.txt) and start with VISHIST_REQUIRE_DATASETS(), so without the folder they are
// reported as skipped, never passed.
bool datasets_present();
// The project root (for data/, kernels/, the built CLI).
std::filesystem::path project_dir();
// A fresh empty directory under the system temp dir, unique per call.
std::filesystem::path temp_dir(const std::string& tag);
void write_file(const std::filesystem::path& path, const std::string& bytes);
// The whole file as bytes ("" when it cannot be opened).
std::string read_file(const std::filesystem::path& path);

// A volume read once per test process and kept: "data/..." is shipped in the repository, anything else is relative
// to the datasets folder.
const Volume& cached_volume(const std::string& relative);

// The built CLI, beside the test executables' folder (build/vishist).
std::filesystem::path vishist_binary();
struct CliRun {
    int status;  // exit status, 128 + signal when killed
    std::string out, err;
};
// Runs `prefix vishist args` through bash in the project folder (prefix: env assignments, ulimit, setpriv), with
// stdout and stderr into DIR/stdout.txt and DIR/stderr.txt (so stderr is not a terminal); the files are kept.
CliRun run_vishist(const std::string& args, const std::filesystem::path& dir, const std::string& prefix = "");
// Starts vishist with ARGS (no shell) and its stderr into STDERR_PATH; returns the child's pid (-1 on failure).
pid_t spawn_vishist(const std::vector<std::string>& args, const std::filesystem::path& stderr_path);

// A uint8 volume of dims n with every voxel = value (spacing s).
Volume constant_volume(std::array<std::int64_t, 3> dims, double value, std::array<double, 3> spacing = {1, 1, 1});

// The voxels of a uint8 volume stored as `type` (v * 257 for uint16, v * 100 - 9000 for int16, v / 7 for float):
// the same scene in every voxel type, for the tests that run a march on each.
Volume widened(const Volume& bytes, VoxelType type);

// Every voxel type, for the tests that run a march on each (with widened).
inline constexpr VoxelType kVoxelTypes[] = {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32};

}  // namespace vh::test

#define VISHIST_REQUIRE_DATASETS()                                                                          \
    do {                                                                                                    \
        if (!::vh::test::datasets_present())                                                                \
            GTEST_SKIP() << "datasets folder " << ::vh::test::shared_data("").string()                      \
                         << " not found: set VISHIST_DATA to run the tests labelled `datasets`";            \
    } while (0)

// Helpers shared by the test executables: synthetic volumes, temp files, data paths.
#pragma once
#include <filesystem>
#include <string>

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

// A uint8 volume of dims n with every voxel = value (spacing s).
Volume constant_volume(std::array<std::int64_t, 3> dims, double value, std::array<double, 3> spacing = {1, 1, 1});

}  // namespace vh::test

#define VISHIST_REQUIRE_DATASETS()                                                                          \
    do {                                                                                                    \
        if (!::vh::test::datasets_present())                                                                \
            GTEST_SKIP() << "datasets folder " << ::vh::test::shared_data("").string()                      \
                         << " not found: set VISHIST_DATA to run the tests labelled `datasets`";            \
    } while (0)

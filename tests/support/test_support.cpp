// Shared test helpers: paths into the datasets folder ($VISHIST_DATA or ../shared/data) and the project, temp dirs, synthetic volumes.
#include "support/test_support.hpp"

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <unistd.h>

namespace vh::test {

std::filesystem::path shared_data(const std::string& relative) {
    const char* from_env = std::getenv("VISHIST_DATA");
    const std::filesystem::path root = from_env && *from_env ? from_env : VISHIST_SHARED_DATA;
    return relative.empty() ? root : root / relative;
}

bool datasets_present() { return std::filesystem::is_directory(shared_data("")); }
std::filesystem::path project_dir() { return std::filesystem::path(VISHIST_PROJECT_DIR); }

std::filesystem::path temp_dir(const std::string& tag) {
    static std::atomic<int> counter{0};
    auto dir = std::filesystem::temp_directory_path() /
               ("vishist-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

Volume constant_volume(std::array<std::int64_t, 3> dims, double value, std::array<double, 3> spacing) {
    Volume v;
    v.path = "<constant>";
    v.dims = dims;
    v.spacing = spacing;
    v.type = VoxelType::UInt8;
    v.data.assign(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]), std::byte{static_cast<unsigned char>(value)});
    return v;
}

}  // namespace vh::test

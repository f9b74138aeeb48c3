// Shared test helpers: paths into the datasets folder ($VISHIST_DATA or ../shared/data) and the project, temp dirs, synthetic volumes.
#include "support/test_support.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "io/volume_reader.hpp"

extern char** environ;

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

std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const Volume& cached_volume(const std::string& relative) {
    static std::map<std::string, Volume> cache;
    auto it = cache.find(relative);
    if (it == cache.end()) {
        const bool shipped = relative.rfind("data/", 0) == 0;
        const auto path = shipped ? project_dir() / relative : shared_data(relative);
        it = cache.emplace(relative, read_volume(path.string())).first;
    }
    return it->second;
}

std::filesystem::path vishist_binary() {
    return std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "vishist";
}

CliRun run_vishist(const std::string& args, const std::filesystem::path& dir, const std::string& prefix) {
    const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string command = "cd '" + project_dir().string() + "' && " + prefix + " '" + vishist_binary().string() +
                                "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
    const int raw = std::system(("bash -c \"" + command + "\"").c_str());
    const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    return {status, read_file(out), read_file(err)};
}

pid_t spawn_vishist(const std::vector<std::string>& args, const std::filesystem::path& stderr_path) {
    const std::string bin = vishist_binary().string();
    std::vector<std::string> all = {bin};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    pid_t pid = -1;
    if (posix_spawn(&pid, bin.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&actions);
    return pid;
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

Volume widened(const Volume& bytes, VoxelType type) {
    if (type == VoxelType::UInt8) return bytes;  // the scene as it is (a float written into a byte slot overflowed)
    Volume out = bytes;
    out.type = type;
    out.data.assign(static_cast<std::size_t>(bytes.voxel_count()) * voxel_size(type), std::byte{0});
    for (std::int64_t i = 0; i < bytes.voxel_count(); ++i) {
        const int v = std::to_integer<int>(bytes.data[static_cast<std::size_t>(i)]);
        std::byte* at = out.data.data() + i * static_cast<std::int64_t>(voxel_size(type));
        if (type == VoxelType::UInt16) {
            const std::uint16_t x = static_cast<std::uint16_t>(v * 257);
            std::memcpy(at, &x, 2);
        } else if (type == VoxelType::Int16) {
            const std::int16_t x = static_cast<std::int16_t>(v * 100 - 9000);
            std::memcpy(at, &x, 2);
        } else {
            const float x = static_cast<float>(v) / 7.0f;
            std::memcpy(at, &x, 4);
        }
    }
    return out;
}

}  // namespace vh::test

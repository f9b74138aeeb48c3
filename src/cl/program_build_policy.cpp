// The command-line tool's program build policy, read from the environment.
#include "cl/program_build_policy.hpp"

#include <cstdlib>

namespace vh {

namespace {

std::string env(const char* name) {
    const char* value = std::getenv(name);
    return value ? value : "";
}

std::optional<std::filesystem::path> default_cache_dir() {
    if (const std::string xdg = env("XDG_CACHE_HOME"); !xdg.empty() && xdg.front() == '/')
        return std::filesystem::path(xdg) / "vishist";
    if (const std::string home = env("HOME"); !home.empty()) return std::filesystem::path(home) / ".cache" / "vishist";
    return std::nullopt;  // nowhere to keep it: every run builds
}

}  // namespace

// Names as in PoCL's kernel cache: the local size, "goffs0" for launches at global offset 0, "smallgrid". These are
// the work-groups of the histogram kernels on a CPU device (1 x 1 x 1: the CPU layout, and PoCL's own choice for the
// packet kernels' NullRange), at offset 0 and past it (chunked launches). Each costs a compile in the child when the
// cache is cold, so the rarer shapes (the 64 x 1 x 1 helpers of --march adaptive, the GPU layout) are left out: a
// launch with a shape not listed runs the same code, PoCL compiling that work-group function in the command's process.
const char* pocl_binary_specializations() { return "1-1-1-goffs0-smallgrid,1-1-1-smallgrid"; }

ProgramBuildPolicy command_line_build_policy(std::uint64_t volume_bytes) {
    ProgramBuildPolicy policy;
    const std::string cache = env("VISHIST_PROGRAM_CACHE");
    if (cache == "0" || cache == "off")
        policy.cache_dir = std::nullopt;
    else if (!cache.empty())
        policy.cache_dir = std::filesystem::path(cache);
    else
        policy.cache_dir = default_cache_dir();
    const std::string child = env("VISHIST_BUILD_CHILD");
    if (child == "1" || (child != "0" && volume_bytes >= child_build_min_volume_bytes))
        policy.child_executable = "/proc/self/exe";
    return policy;
}

}  // namespace vh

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

// Names as in PoCL's kernel cache: the local size, "goffs0" for launches at global offset 0, "smallgrid". Every
// kernel of a program gets the program's list; each entry costs a compile in the child when the cache is cold, so the
// list holds the work-groups the command launches on a CPU device and no more: 1 x 1 x 1 (the CPU layout, and
// PoCL's own choice for the packet kernels' NullRange) at offset 0 and past it (chunked launches), and 64 x 1 x 1
// at offset 0 for the brick and slab helpers of the programs that have them (render/visibility.cpp,
// visibility_packet_sums.cpp, slab_visibility.cpp). "smallgrid" holds while the widest launch dimension is under
// PoCL's limit: the image's packets are, the one-item-per-brick helpers of a volume large enough for the child
// (a brick grid of 64 x 64 x 50 for the 512 x 512 x 400 CT, 204 800 items wide) are not. A launch of another shape (the GPU layout forced onto PoCL) still runs the same code: PoCL
// then compiles that work-group function in the command's process (its memory, never its results).
std::string pocl_binary_specializations(const std::string& kernel_file) {
    std::string list = "1-1-1-goffs0-smallgrid,1-1-1-smallgrid";
    for (const char* with_helpers : {"visibility.cl", "visibility_packet_sums.cl", "slab_visibility.cl"})
        if (kernel_file == with_helpers) list += ",64-1-1-goffs0";
    return list;
}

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

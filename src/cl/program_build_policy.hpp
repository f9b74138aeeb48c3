// Where and how programs are built: the one place that decides the binary cache and the build in a child process.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace vh {

struct ProgramBuildPolicy {
    // The program binary cache's folder; nullopt: none (every run builds from source).
    std::optional<std::filesystem::path> cache_dir;
    // The cache's bound: the oldest entries go past it (an entry is 0.1-0.4 MB; a run needs 1-4 of them).
    std::uint64_t cache_max_bytes = std::uint64_t{256} << 20;
    // The executable that builds a program in a child process (`<it> --build-program-child`), so this process never
    // holds the compiler's memory; nullopt: build in this process.
    std::optional<std::string> child_executable;
};

// The work-group functions a child puts into the binary of kernels/<kernel_file> besides PoCL's generic one (the
// value of POCL_BINARY_SPECIALIZE_WG; program_build_policy.cpp says which and why).
std::string pocl_binary_specializations(const std::string& kernel_file);

// The library's policy (the API, Python, tests): build in this process, no files written, as OpenCL programs do.
inline ProgramBuildPolicy in_process_build_policy() { return {}; }

// The command-line tool's policy for a command on a volume of `volume_bytes`, from the environment (docs/cli.md,
// "Environment"): VISHIST_PROGRAM_CACHE unset, the cache in $XDG_CACHE_HOME/vishist (else ~/.cache/vishist); 0 or
// off, no cache; else the cache's folder. VISHIST_BUILD_CHILD unset, a child builds for volumes of at least
// child_build_min_volume_bytes; 1, always; 0, never (a build in this process, for debugging a build).
ProgramBuildPolicy command_line_build_policy(std::uint64_t volume_bytes);

// Below this volume size the child is not worth its start (docs/performance.md, "Peak memory"): the compiler's
// memory, which the child keeps out of the command, is then the larger part of the command's peak either way.
inline constexpr std::uint64_t child_build_min_volume_bytes = std::uint64_t{64} << 20;

}  // namespace vh

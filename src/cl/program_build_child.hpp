// Building a program in a child process, so the compiler's memory (PoCL keeps LLVM's after a build) is never ours.
#pragma once
#include <optional>
#include <string>

#include "cl/program_binary_cache.hpp"

namespace vh {

// The first argument that makes the executable a program-building child instead of the command-line tool.
inline constexpr const char* program_build_child_flag = "--build-program-child";

// Runs `executable --build-program-child <device> <options> <specializations> <this pid>` with `source` on its standard input
// and returns the program binary it writes to its standard output (with the work-group functions `specializations`
// names, cl/program_build_policy.hpp); nullopt when the child cannot start, fails, is killed or writes
// nothing (the caller then builds in this process, which reports any build error with its log).
std::optional<ProgramBinary> build_program_in_child(const std::string& executable, const std::string& device,
                                                    const std::string& options, const std::string& specializations,
                                                    const std::string& source);

// The child's side, called from main before anything else when argv[1] is the flag: builds the source read from
// standard input on the device `argv[2]` (a ClRuntime device filter) with options `argv[3]` and PoCL's work-group
// specializations `argv[4]`, writes the binary to standard output; it dies with its parent, whose pid is `argv[5]`. Returns the exit status (0: the binary was written).
int run_program_build_child(int argc, char** argv);

}  // namespace vh

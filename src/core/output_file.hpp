// Writing an output file where the user points: regular files atomically, symlinks followed, FIFOs/devices/"-" directly.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

namespace vh {

// What an output path leads to once symlinks are followed.
enum class OutputKind {
    File,            // a regular file or nothing yet: written to a temporary file beside it, then renamed over it
    Stream,          // a FIFO, character device or socket: opened and written in place, never replaced
    StandardOutput,  // "-": written to file descriptor 1
};

struct OutputTarget {
    std::string given;               // the path as the user wrote it (for messages)
    std::filesystem::path resolved;  // symlinks followed (the final target, which may not exist yet)
    OutputKind kind = OutputKind::File;
};

// Follows symlinks (also a dangling one: its target is created) and classifies the target; throws InputError(path)
// for a directory or a symlink loop.
OutputTarget resolve_output(const std::string& path);

// Checks before long work that `path` can be written as write_output_file would ("-", a FIFO or device, or a file in
// a folder that exists and may be written), so a wrong path fails at once rather than after the work; throws the
// InputError write_output_file would. Writes nothing and opens no FIFO.
void check_output_path(const std::string& path);

// Writes `bytes` to `path` as described by OutputKind. A failure (full disk, RLIMIT_FSIZE, unwritable folder)
// throws InputError(path, ...) and leaves an existing file unchanged and no temporary file behind; an interrupt
// (core/interrupt.hpp) while writing removes the temporary file too.
void write_output_file(const std::string& path, std::string_view bytes);

}  // namespace vh

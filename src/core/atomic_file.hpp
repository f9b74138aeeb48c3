// Writing a whole file so that a failure never leaves half of it behind.
#pragma once
#include <string>

namespace vh {

// Writes `text` to `path` (write_output_file: a temporary file and a rename for regular files, symlinks followed,
// FIFOs, devices and "-" written in place); throws InputError on failure.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace vh

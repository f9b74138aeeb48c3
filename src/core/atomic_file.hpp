// Writing a whole file so that a failure never leaves half of it behind.
#pragma once
#include <string>

namespace vh {

// Writes `text` to `path` through a temporary file and a rename; throws InputError on failure.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace vh

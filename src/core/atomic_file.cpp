// Atomic file writes: the output rules of core/output_file.hpp (temporary file beside the resolved target, then a
// rename; FIFOs, devices and "-" written in place).
#include "core/atomic_file.hpp"

#include "core/output_file.hpp"

namespace vh {

void write_text_atomically(const std::string& path, const std::string& text) { write_output_file(path, text); }

}  // namespace vh

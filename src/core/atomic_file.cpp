// Atomic file writes: a temporary file beside the target, then a rename.
#include "core/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/error.hpp"

namespace vh {

void write_text_atomically(const std::string& path, const std::string& text) {
    const std::filesystem::path target(path);
    const std::filesystem::path temp =
        target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out) throw InputError(path, "cannot open for writing");
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) {
            out.close();
            std::filesystem::remove(temp);
            throw InputError(path, "write failed");
        }
    }
    std::error_code ec;
    std::filesystem::rename(temp, target, ec);
    if (ec) {
        std::filesystem::remove(temp);
        throw InputError(path, "cannot replace file: " + ec.message());
    }
}

}  // namespace vh

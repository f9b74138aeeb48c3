// The vishist executable's image codec: OpenImageIO is loaded (as the module libvishist_oiio.so, built from
// src/image/oiio_codec.cpp) only when a command first draws, writes or reads an image. Linked into the executable
// instead of oiio_codec.cpp, so `histogram`, `sweep` without images and the rest never map OpenImageIO and the ~260
// libraries it needs (~125 MB resident; docs/performance.md "Peak memory").
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "image/oiio_codec.hpp"

namespace vh::oiio {

namespace {

std::filesystem::path executable_dir() {
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path{} : self.parent_path();
}

// Where the module is looked for, first match wins: beside the executable (the build tree), then the installed
// module directory relative to the executable's and at its configured absolute place.
std::vector<std::filesystem::path> module_candidates() {
    const std::filesystem::path dir = executable_dir();
    std::vector<std::filesystem::path> out;
    if (!dir.empty()) {
        out.push_back(dir / VISHIST_OIIO_MODULE_NAME);
        out.push_back(dir / VISHIST_OIIO_MODULE_RELDIR / VISHIST_OIIO_MODULE_NAME);
    }
    out.push_back(std::filesystem::path(VISHIST_OIIO_MODULE_DIR) / VISHIST_OIIO_MODULE_NAME);
    return out;
}

const Codec& load_codec() {
    std::string tried;
    for (const auto& path : module_candidates()) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) {
            tried += (tried.empty() ? "" : ", ") + path.string();
            continue;
        }
        // Kept loaded until the process ends: the codec's functions are called from anywhere after this.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) throw Error("cannot load the image module " + path.string() + ": " + dlerror());
        using Entry = const Codec* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, "vishist_oiio_codec"));
        const Codec* codec = entry ? entry() : nullptr;
        if (!codec || codec->abi != kCodecAbi)
            throw Error("the image module " + path.string() + " is not this build's (rebuild or reinstall vishist)");
        return *codec;
    }
    throw Error("cannot find the image module " + std::string(VISHIST_OIIO_MODULE_NAME) + " (looked at " + tried +
                "); reinstall vishist");
}

// The process-wide module, loaded once on first use (a loaded shared library is process-wide by nature).
const Codec& codec() {
    static std::once_flag once;
    static const Codec* loaded = nullptr;
    std::call_once(once, [] { loaded = &load_codec(); });
    return *loaded;
}

}  // namespace

TextBox text_size(const std::string& text, int size, const char* font) { return codec().text_size(text, size, font); }

bool render_text(float* rgb, int width, int height, int x, int y, const std::string& text, int size, const char* font,
                 const float color[3], std::string& error) {
    return codec().render_text(rgb, width, height, x, y, text, size, font, color, error);
}

PngStatus encode_png(const unsigned char* rgb8, int width, int height, std::vector<unsigned char>& encoded,
                     std::string& error) {
    return codec().encode_png(rgb8, width, height, encoded, error);
}

bool read_image(const std::string& path, int& width, int& height, int& channels, std::vector<float>& pixels,
                std::string& error) {
    return codec().read_image(path, width, height, channels, pixels, error);
}

}  // namespace vh::oiio

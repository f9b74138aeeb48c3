// The OpenImageIO calls of image.cpp (text metrics and rendering, PNG encoding, image reading) behind plain functions,
// so that the vishist executable can load OpenImageIO only when it draws or writes an image (src/cli/image_module.cpp,
// docs/performance.md "Peak memory"): loading it maps ~260 libraries and costs ~125 MB of resident memory.
#pragma once
#include <string>
#include <vector>

namespace vh::oiio {

struct TextBox {
    bool defined = false;
    int xbegin = 0, ybegin = 0, width = 0, height = 0;
};

enum class PngStatus { Ok, NoWriter, CannotOpen, WriteFailed };

// The box of `text` at `size` in the font (defined = false when the font is missing).
TextBox text_size(const std::string& text, int size, const char* font);
// Draws `text` into an RGB float canvas of width x height pixels with its baseline at (x, y); false with `error`.
bool render_text(float* rgb, int width, int height, int x, int y, const std::string& text, int size, const char* font,
                 const float color[3], std::string& error);
// Encodes 8-bit RGB pixels as PNG (compression level 6) into `encoded`; `error` holds OpenImageIO's message.
PngStatus encode_png(const unsigned char* rgb8, int width, int height, std::vector<unsigned char>& encoded,
                     std::string& error);
// Reads the first subimage of any file OpenImageIO knows as floats (all its channels); false with `error`.
bool read_image(const std::string& path, int& width, int& height, int& channels, std::vector<float>& pixels,
                std::string& error);

// The functions above as a table, exported by the loadable module (vishist_oiio_codec()).
struct Codec {
    int abi;
    TextBox (*text_size)(const std::string&, int, const char*);
    bool (*render_text)(float*, int, int, int, int, const std::string&, int, const char*, const float*, std::string&);
    PngStatus (*encode_png)(const unsigned char*, int, int, std::vector<unsigned char>&, std::string&);
    bool (*read_image)(const std::string&, int&, int&, int&, std::vector<float>&, std::string&);
};
constexpr int kCodecAbi = 1;

}  // namespace vh::oiio

extern "C" const vh::oiio::Codec* vishist_oiio_codec();

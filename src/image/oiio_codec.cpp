// OpenImageIO behind the functions of oiio_codec.hpp: linked into the library, the Python module and the tests, and
// built as the module libvishist_oiio.so that the vishist executable loads on first use.
#include "image/oiio_codec.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

namespace vh::oiio {

TextBox text_size(const std::string& text, int size, const char* font) {
    const OIIO::ROI box = OIIO::ImageBufAlgo::text_size(text, size, font);
    if (!box.defined()) return {};
    return {true, box.xbegin, box.ybegin, box.width(), box.height()};
}

bool render_text(float* rgb, int width, int height, int x, int y, const std::string& text, int size, const char* font,
                 const float color[3], std::string& error) {
    OIIO::ImageBuf buffer(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT), rgb);
    if (OIIO::ImageBufAlgo::render_text(buffer, x, y, text, size, font, color)) return true;
    error = buffer.geterror();
    return false;
}

PngStatus encode_png(const unsigned char* rgb8, int width, int height, std::vector<unsigned char>& encoded,
                     std::string& error) {
    OIIO::Filesystem::IOVecOutput memory(encoded);
    auto out = OIIO::ImageOutput::create("png");
    if (!out) {
        error = OIIO::geterror();
        return PngStatus::NoWriter;
    }
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("png:compressionLevel", 6);
    if (!out->set_ioproxy(&memory) || !out->open("memory.png", spec)) {
        error = out->geterror();
        return PngStatus::CannotOpen;
    }
    const bool ok = out->write_image(OIIO::TypeDesc::UINT8, rgb8);
    const bool closed = out->close();
    if (ok && closed) return PngStatus::Ok;
    error = out->geterror();
    return PngStatus::WriteFailed;
}

bool read_image(const std::string& path, int& width, int& height, int& channels, std::vector<float>& pixels,
                std::string& error) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        error = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    width = spec.width, height = spec.height, channels = spec.nchannels;
    pixels.assign(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels, 0.0f);
    if (in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) return true;
    error = in->geterror();
    return false;
}

}  // namespace vh::oiio

extern "C" const vh::oiio::Codec* vishist_oiio_codec() {
    static const vh::oiio::Codec codec{vh::oiio::kCodecAbi, vh::oiio::text_size, vh::oiio::render_text,
                                       vh::oiio::encode_png, vh::oiio::read_image};
    return &codec;
}

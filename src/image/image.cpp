// RGB canvas drawing and PNG input/output through OpenImageIO (its calls in oiio_codec.cpp).
#include "image/image.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "core/error.hpp"
#include "core/output_file.hpp"
#include "image/oiio_codec.hpp"

namespace vh {

namespace {
constexpr const char* kFont = "DejaVuSans";
}

bool operator==(const Rgb& a, const Rgb& b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
Rgb mix(const Rgb& a, const Rgb& b, double t) {
    return {static_cast<float>(a.r + (b.r - a.r) * t), static_cast<float>(a.g + (b.g - a.g) * t),
            static_cast<float>(a.b + (b.b - a.b) * t)};
}
Rgb scale(const Rgb& c, double k) {
    return {static_cast<float>(c.r * k), static_cast<float>(c.g * k), static_cast<float>(c.b * k)};
}

RgbImage::RgbImage(int width, int height, Rgb fill) : width_(width), height_(height) {
    if (width < 0 || height < 0) throw UsageError("image size must not be negative");
    pixels_.resize(static_cast<std::size_t>(width) * height * 3);
    for (std::size_t i = 0; i < pixels_.size(); i += 3) {
        pixels_[i] = fill.r;
        pixels_[i + 1] = fill.g;
        pixels_[i + 2] = fill.b;
    }
}

Rgb RgbImage::at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
    return {pixels_[i], pixels_[i + 1], pixels_[i + 2]};
}

void RgbImage::set(int x, int y, Rgb c) {
    if (!contains(x, y)) return;
    const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
    pixels_[i] = c.r;
    pixels_[i + 1] = c.g;
    pixels_[i + 2] = c.b;
}

void RgbImage::blend(int x, int y, Rgb c, double alpha) {
    if (!contains(x, y) || alpha <= 0.0) return;
    set(x, y, alpha >= 1.0 ? c : mix(at(x, y), c, alpha));
}

void RgbImage::fill_rect(int x0, int y0, int x1, int y1, Rgb c, double alpha) {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, width_), y1 = std::min(y1, height_);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) blend(x, y, c, alpha);
}

void RgbImage::outline_rect(int x0, int y0, int x1, int y1, Rgb c) {
    fill_rect(x0, y0, x1, y0 + 1, c);
    fill_rect(x0, y1 - 1, x1, y1, c);
    fill_rect(x0, y0, x0 + 1, y1, c);
    fill_rect(x1 - 1, y0, x1, y1, c);
}

void RgbImage::draw_line(double x0, double y0, double x1, double y1, Rgb c, double w) {
    // Coverage from the distance of each pixel centre to the segment, with a one-pixel soft edge.
    const double half = w / 2.0;
    const int xmin = static_cast<int>(std::floor(std::min(x0, x1) - half - 1)),
              xmax = static_cast<int>(std::ceil(std::max(x0, x1) + half + 1));
    const int ymin = static_cast<int>(std::floor(std::min(y0, y1) - half - 1)),
              ymax = static_cast<int>(std::ceil(std::max(y0, y1) + half + 1));
    const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
    for (int y = std::max(ymin, 0); y <= std::min(ymax, height_ - 1); ++y)
        for (int x = std::max(xmin, 0); x <= std::min(xmax, width_ - 1); ++x) {
            const double px = x + 0.5, py = y + 0.5;
            const double t = len2 > 0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / len2, 0.0, 1.0) : 0.0;
            const double d = std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
            blend(x, y, c, std::clamp(half + 0.5 - d, 0.0, 1.0));
        }
}

void RgbImage::fill_disc(double cx, double cy, double radius, Rgb c) {
    for (int y = static_cast<int>(cy - radius - 1); y <= static_cast<int>(cy + radius + 1); ++y)
        for (int x = static_cast<int>(cx - radius - 1); x <= static_cast<int>(cx + radius + 1); ++x)
            blend(x, y, c, std::clamp(radius + 0.5 - std::hypot(x + 0.5 - cx, y + 0.5 - cy), 0.0, 1.0));
}

void RgbImage::paste(const RgbImage& src, int x, int y) {
    for (int j = 0; j < src.height(); ++j)
        for (int i = 0; i < src.width(); ++i) set(x + i, y + j, src.at(i, j));
}

void RgbImage::draw_text(int x, int y, const std::string& text, int size, Rgb color, TextAlign align) {
    if (text.empty() || width_ == 0 || height_ == 0) return;
    const oiio::TextBox box = oiio::text_size(text, size, kFont);
    if (!box.defined)
        throw Error("cannot draw text: no font '" + std::string(kFont) + "' found (install fonts-dejavu-core)");
    // OpenImageIO asserts on text that leaves the image, so the text is drawn into a small canvas holding a copy of
    // the pixels under it, and the part inside the image is copied back.
    const int left = align == TextAlign::Left ? x : align == TextAlign::Center ? x - box.width / 2 : x - box.width;
    const int pad = size / 2 + 2;
    const int ox = left + box.xbegin - pad, oy = y + box.ybegin - pad;
    const int w = box.width + 2 * pad, h = box.height + 2 * pad;
    std::vector<float> patch(static_cast<std::size_t>(w) * h * 3, 0.0f);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            if (contains(ox + i, oy + j)) {
                const Rgb c = at(ox + i, oy + j);
                float* p = &patch[(static_cast<std::size_t>(j) * w + i) * 3];
                p[0] = c.r, p[1] = c.g, p[2] = c.b;
            }
    const float rgb[3] = {color.r, color.g, color.b};
    std::string error;
    if (!oiio::render_text(patch.data(), w, h, left - ox, y - oy, text, size, kFont, rgb, error))
        throw Error("cannot draw text: " + error);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const float* p = &patch[(static_cast<std::size_t>(j) * w + i) * 3];
            set(ox + i, oy + j, {p[0], p[1], p[2]});
        }
}

std::vector<unsigned char> RgbImage::to_8bit() const {
    std::vector<unsigned char> out(pixels_.size());
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
        const float v = std::isfinite(pixels_[i]) ? std::clamp(pixels_[i], 0.0f, 1.0f) : 0.0f;
        out[i] = static_cast<unsigned char>(std::lround(v * 255.0f));
    }
    return out;
}

int text_width(const std::string& text, int size) {
    if (text.empty()) return 0;
    const oiio::TextBox box = oiio::text_size(text, size, kFont);
    return box.defined ? box.width : 0;
}

void write_png(const RgbImage& image, const std::string& path) {
    if (image.width() < 1 || image.height() < 1) throw UsageError(path + ": cannot write an empty image");
    // Encoded in memory, then written by write_output_file (symlinks followed, FIFOs and "-" in place, atomic).
    const std::vector<unsigned char> bytes = image.to_8bit();
    std::vector<unsigned char> encoded;
    std::string error;
    switch (oiio::encode_png(bytes.data(), image.width(), image.height(), encoded, error)) {
        case oiio::PngStatus::Ok: break;
        case oiio::PngStatus::NoWriter: throw InputError(path, "OpenImageIO has no PNG writer: " + error);
        case oiio::PngStatus::CannotOpen: throw InputError(path, "cannot encode PNG: " + error);
        case oiio::PngStatus::WriteFailed: throw InputError(path, "PNG encoding failed: " + error);
    }
    write_output_file(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

RgbImage read_image(const std::string& path) {
    int width = 0, height = 0, channels = 0;
    std::vector<float> all;
    std::string error;
    if (!oiio::read_image(path, width, height, channels, all, error))
        throw InputError(path, "cannot read image: " + error);
    RgbImage image(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float* p = &all[(static_cast<std::size_t>(y) * width + x) * channels];
            const float r = p[0], g = channels > 1 ? p[1] : p[0], b = channels > 2 ? p[2] : p[0];
            image.set(x, y, {r, g, b});
        }
    return image;
}

}  // namespace vh

// An RGB float canvas with simple drawing (rectangles, lines, discs, text) and atomic PNG writing via OpenImageIO.
#pragma once
#include <string>
#include <vector>

namespace vh {

struct Rgb {
    float r = 0.0f, g = 0.0f, b = 0.0f;
};
bool operator==(const Rgb& a, const Rgb& b);
Rgb mix(const Rgb& a, const Rgb& b, double t);  // (1-t) a + t b
Rgb scale(const Rgb& c, double k);

enum class TextAlign { Left, Center, Right };

// Pixels row-major from the top-left corner, three floats per pixel (values in [0,1] are displayed; PNG clamps).
class RgbImage {
public:
    RgbImage() = default;
    RgbImage(int width, int height, Rgb fill = {});

    int width() const { return width_; }
    int height() const { return height_; }
    bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
    Rgb at(int x, int y) const;
    void set(int x, int y, Rgb color);
    // Alpha-blends `color` over the pixel; outside the image does nothing.
    void blend(int x, int y, Rgb color, double alpha);
    // Fills [x0, x1) x [y0, y1), clipped to the image.
    void fill_rect(int x0, int y0, int x1, int y1, Rgb color, double alpha = 1.0);
    void outline_rect(int x0, int y0, int x1, int y1, Rgb color);
    // An antialiased line of the given width (pixel centres at integer + 0.5 are not assumed: coordinates are pixels).
    void draw_line(double x0, double y0, double x1, double y1, Rgb color, double width = 1.0);
    void fill_disc(double cx, double cy, double radius, Rgb color);
    // Copies `src` with its top-left corner at (x, y), clipped.
    void paste(const RgbImage& src, int x, int y);
    // Text with its baseline at y, using OpenImageIO's FreeType renderer (DejaVu Sans). Throws Error without a font.
    void draw_text(int x, int y, const std::string& text, int size, Rgb color, TextAlign align = TextAlign::Left);

    const std::vector<float>& data() const { return pixels_; }
    std::vector<float>& data() { return pixels_; }
    // Clamped, rounded 8-bit RGB, as written to PNG.
    std::vector<unsigned char> to_8bit() const;

private:
    int width_ = 0, height_ = 0;
    std::vector<float> pixels_;
};

// Width in pixels of `text` at `size` (0 when no font is available).
int text_width(const std::string& text, int size);

// Writes 8-bit RGB PNG through a temporary file in the same directory and a rename; throws InputError on failure.
void write_png(const RgbImage& image, const std::string& path);
// Reads any image OpenImageIO knows as RGB floats in [0,1] (for tests and tools); throws InputError.
RgbImage read_image(const std::string& path);

}  // namespace vh

// Tests of image/image: pixel access, blending, clipped drawing, 8-bit conversion and the PNG round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.hpp"
#include "image/image.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TEST(Image, FillSetAndBlendPixels) {
    RgbImage image(4, 3, {0.1f, 0.2f, 0.3f});
    EXPECT_EQ(image.width(), 4);
    EXPECT_EQ(image.height(), 3);
    EXPECT_EQ(image.data().size(), 4u * 3u * 3u);
    EXPECT_EQ(image.at(3, 2), (Rgb{0.1f, 0.2f, 0.3f}));
    image.set(1, 1, {1.0f, 1.0f, 1.0f});
    EXPECT_EQ(image.at(1, 1), (Rgb{1.0f, 1.0f, 1.0f}));
    image.set(9, 9, {0.5f, 0.5f, 0.5f});  // outside: ignored
    image.blend(0, 0, {1.0f, 0.0f, 0.0f}, 0.25);
    const Rgb c = image.at(0, 0);
    EXPECT_FLOAT_EQ(c.r, 0.1f + (1.0f - 0.1f) * 0.25f);
    EXPECT_FLOAT_EQ(c.g, 0.2f * 0.75f);
    EXPECT_THROW(RgbImage(-1, 2), UsageError);
}

TEST(Image, RectanglesAreClippedToTheImage) {
    RgbImage image(5, 5);
    image.fill_rect(-10, 3, 100, 100, {1.0f, 0.0f, 0.0f});
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 5; ++x) EXPECT_EQ(image.at(x, y).r, y >= 3 ? 1.0f : 0.0f) << x << "," << y;
    RgbImage outline(5, 4);
    outline.outline_rect(0, 0, 5, 4, {0.0f, 1.0f, 0.0f});
    int lit = 0;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 5; ++x) lit += outline.at(x, y).g == 1.0f;
    EXPECT_EQ(lit, 2 * 5 + 2 * 2);  // the border of a 5 x 4 rectangle
    EXPECT_EQ(outline.at(2, 1).g, 0.0f);
}

TEST(Image, AHorizontalLineCoversItsRowsAndLeavesTheOthers) {
    RgbImage image(20, 9);
    image.draw_line(2.0, 4.5, 17.0, 4.5, {1.0f, 1.0f, 1.0f}, 1.0);
    EXPECT_FLOAT_EQ(image.at(10, 4).r, 1.0f);  // centre row fully covered
    EXPECT_EQ(image.at(10, 1).r, 0.0f);
    EXPECT_EQ(image.at(10, 7).r, 0.0f);
}

TEST(Image, DiscCoverageFallsOffAtItsEdge) {
    RgbImage image(21, 21);
    image.fill_disc(10.5, 10.5, 5.0, {1.0f, 1.0f, 1.0f});
    EXPECT_FLOAT_EQ(image.at(10, 10).r, 1.0f);
    EXPECT_EQ(image.at(0, 0).r, 0.0f);
    double area = 0.0;
    for (float v : image.data()) area += v;
    EXPECT_NEAR(area / 3.0, M_PI * 25.0, 0.05 * M_PI * 25.0);
}

TEST(Image, PasteCopiesWithClipping) {
    RgbImage small(2, 2, {0.5f, 0.5f, 0.5f}), big(3, 3);
    big.paste(small, 2, 2);  // only (2, 2) lands inside
    EXPECT_EQ(big.at(2, 2), (Rgb{0.5f, 0.5f, 0.5f}));
    EXPECT_EQ(big.at(1, 1), (Rgb{}));
}

TEST(Image, EightBitConversionClampsRoundsAndZeroesNonFinite) {
    RgbImage image(2, 1);
    image.set(0, 0, {-0.5f, 0.5f, 2.0f});
    image.set(1, 0, {std::numeric_limits<float>::quiet_NaN(), 1.0f / 255.0f * 0.49f, 254.6f / 255.0f});
    const std::vector<unsigned char> b = image.to_8bit();
    EXPECT_EQ(b, (std::vector<unsigned char>{0, 128, 255, 0, 0, 255}));
}

TEST(Image, PngRoundTripKeepsEightBitValues) {
    RgbImage image(7, 5);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 7; ++x) image.set(x, y, {x / 6.0f, y / 4.0f, 0.25f});
    const std::filesystem::path path = test::temp_dir("image_png") / "a.png";
    write_png(image, path.string());
    const RgbImage back = read_image(path.string());
    ASSERT_EQ(back.width(), 7);
    ASSERT_EQ(back.height(), 5);
    const std::vector<unsigned char> want = image.to_8bit(), got = back.to_8bit();
    EXPECT_EQ(got, want);
    EXPECT_THROW(write_png(RgbImage(), (path.parent_path() / "empty.png").string()), UsageError);
    EXPECT_THROW(read_image((path.parent_path() / "missing.png").string()), InputError);
}

}  // namespace
}  // namespace vh

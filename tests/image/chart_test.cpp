// Chart and canvas tests: bars land in their bins, the interval band is marked, the TF plot draws its colour band,
// and PNG writing is atomic.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "image/charts.hpp"
#include "image/color_map.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TEST(ChartTest, BarsAndIntervalAreWhereTheyBelong) {
    ChartOptions options;
    options.interval = std::make_pair(0.5, 0.75);
    const std::vector<ChartSeries> series{{"only", {0.0, 1.0, 0.0, 0.5}}};
    const RgbImage image = draw_histogram_chart(series, options);
    const ChartFrame f = make_chart_frame(series, options);
    const int y = static_cast<int>(f.y_pixel(0.23));
    // Bin 1 (x in [0.25, 0.5)) has a bar of the first series colour; bin 0 is empty background.
    const Rgb bar = image.at(static_cast<int>(f.x_pixel(0.37)), y);
    const Rgb expected = mix(Rgb{1, 1, 1}, series_color(0), 0.9);
    EXPECT_NEAR(bar.r, expected.r, 1e-5);
    EXPECT_NEAR(bar.b, expected.b, 1e-5);
    EXPECT_EQ(image.at(static_cast<int>(f.x_pixel(0.13)), y + 3), (Rgb{1, 1, 1}));
    // Bin 2 is empty but inside the interval: the band's colour; bin 3 has a bar over the band.
    const Rgb band = image.at(static_cast<int>(f.x_pixel(0.63)), static_cast<int>(f.y_pixel(0.93)));
    EXPECT_GT(band.r, 0.95f);
    EXPECT_LT(band.b, 0.7f);
}

TEST(ChartTest, LogAxisCoversTheDecades) {
    ChartOptions options;
    options.log_y = true;
    const std::vector<ChartSeries> series{{"a", {1e-4, 0.3, 0.0}}, {"b", {2e-3, 0.01, 0.02}}};
    const ChartFrame f = make_chart_frame(series, options);
    EXPECT_DOUBLE_EQ(f.y_min, 1e-4);
    EXPECT_DOUBLE_EQ(f.y_max, 1.0);
    EXPECT_NO_THROW(draw_histogram_chart(series, options));
    options.style = ChartStyle::Line;
    EXPECT_NO_THROW(draw_histogram_chart(series, options));
}

TEST(ChartTest, TfChartDrawsTheColourBand) {
    TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {1.0, 1.0}};
    tf.color = {{0.0, {1.0, 0.0, 0.0}}, {1.0, {0.0, 0.0, 1.0}}};
    ChartOptions options;
    const RgbImage image = draw_tf_chart(tf, {100, 10, 1, 0}, 0.0, 1.0, options);
    ChartFrame f = make_chart_frame({{"", {1.0}}}, options);
    const int band_y = f.bottom - 32 + 3 + 12;
    const Rgb left = image.at(f.left + 2, band_y), right = image.at(f.right - 2, band_y);
    EXPECT_GT(left.r, 0.95f);
    EXPECT_LT(left.b, 0.05f);
    EXPECT_GT(right.b, 0.95f);
}

TEST(ImageTest, PngWriteIsAtomicAndRoundTrips) {
    RgbImage image(7, 5, {0.2f, 0.4f, 0.6f});
    image.set(3, 2, {1.0f, 0.0f, 0.0f});
    const auto dir = test::temp_dir("png");
    const std::string path = (dir / "x.png").string();
    write_png(image, path);
    const RgbImage back = read_image(path);
    ASSERT_EQ(back.width(), 7);
    ASSERT_EQ(back.height(), 5);
    EXPECT_EQ(back.at(3, 2), (Rgb{1.0f, 0.0f, 0.0f}));
    EXPECT_NEAR(back.at(0, 0).g, 0.4f, 0.5f / 255);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
    EXPECT_THROW(write_png(image, (dir / "missing" / "y.png").string()), InputError);
}

TEST(ImageTest, TextIsDrawn) {
    RgbImage image(120, 30);
    image.draw_text(5, 20, "vishist", 16, {1, 1, 1});
    float sum = 0;
    for (float v : image.data()) sum += v;
    EXPECT_GT(sum, 20.0f);
    EXPECT_GT(text_width("vishist", 16), 20);
}

}  // namespace
}  // namespace vh

// Tests of image/color_map: the red-yellow-green visibility scale (ends, middle, clamping, monotone hue) and the series palette.
#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <tuple>

#include "image/color_map.hpp"

namespace vh {
namespace {

TEST(ColorMap, VisibilityGoesFromRedThroughYellowToGreenAndClamps) {
    const Rgb red = visibility_color(0.0), yellow = visibility_color(0.5), green = visibility_color(1.0);
    EXPECT_GT(red.r, 0.8f);
    EXPECT_LT(red.g, 0.05f);
    EXPECT_GT(yellow.r, 0.8f);
    EXPECT_GT(yellow.g, 0.8f);
    EXPECT_LT(green.r, 0.05f);
    EXPECT_GT(green.g, 0.9f);
    EXPECT_EQ(visibility_color(-3.0), red);
    EXPECT_EQ(visibility_color(7.0), green);
    // Red falls and green rises monotonically along the scale, so a larger level never looks less visible.
    Rgb previous = red;
    for (int i = 1; i <= 100; ++i) {
        const Rgb c = visibility_color(i / 100.0);
        EXPECT_LE(c.r, previous.r + 1e-6f) << i;
        EXPECT_GE(c.g, previous.g - 1e-6f) << i;
        previous = c;
    }
}

TEST(ColorMap, SeriesColoursAreDistinctForEightSeriesThenCycle) {
    std::set<std::tuple<float, float, float>> seen;
    for (int i = 0; i < 8; ++i) {
        const Rgb c = series_color(i);
        seen.insert({c.r, c.g, c.b});
        EXPECT_EQ(series_color(i + 8), c);
    }
    EXPECT_EQ(seen.size(), 8u);
    EXPECT_EQ(series_color(-1), series_color(0));
}

}  // namespace
}  // namespace vh

// Colour maps of the figures: red-to-green visibility, the series palette of the charts.
#pragma once
#include "image/image.hpp"

namespace vh {

// level 0 = red (invisible), 0.5 = yellow, 1 = green (most visible); clamped to [0, 1].
Rgb visibility_color(double level);
// A distinct colour for chart series i (cycles after 8).
Rgb series_color(int index);

}  // namespace vh

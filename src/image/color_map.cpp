// Colour map definitions shared by the ring figure and the charts.
#include "image/color_map.hpp"

#include <algorithm>
#include <array>

namespace vh {

Rgb visibility_color(double level) {
    const double t = std::clamp(level, 0.0, 1.0);
    // Red -> yellow -> green, slightly darkened in the middle so yellow does not dominate.
    if (t < 0.5) return {0.9f, static_cast<float>(0.85 * (t / 0.5)), 0.05f};
    return {static_cast<float>(0.9 * (1.0 - t) / 0.5), static_cast<float>(0.85 + 0.1 * (t - 0.5) / 0.5), 0.05f};
}

Rgb series_color(int index) {
    static constexpr std::array<Rgb, 8> palette{{{0.12f, 0.47f, 0.71f},
                                                 {1.0f, 0.50f, 0.05f},
                                                 {0.17f, 0.63f, 0.17f},
                                                 {0.84f, 0.15f, 0.16f},
                                                 {0.58f, 0.40f, 0.74f},
                                                 {0.55f, 0.34f, 0.29f},
                                                 {0.89f, 0.47f, 0.76f},
                                                 {0.5f, 0.5f, 0.5f}}};
    return palette[static_cast<std::size_t>(std::max(index, 0)) % palette.size()];
}

}  // namespace vh

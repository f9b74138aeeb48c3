// Drawing of the sweep figure: ring cells, centre rendering, colour bar and labels.
#include "image/ring_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"
#include "image/color_map.hpp"

namespace vh {

namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;
constexpr int kLegendWidth = 260;

// Smallest absolute difference of two angles in degrees.
double angle_distance(double a, double b) {
    double d = std::fmod(std::abs(a - b), 360.0);
    return d > 180.0 ? 360.0 - d : d;
}

std::string format(const char* fmt, double value) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, fmt, value);
    return buffer;
}

}  // namespace

std::pair<double, double> RingLayout::cell_center(int view, int bin) const {
    const double radius = inner_radius + (bin + 0.5) * (outer_radius - inner_radius) / bins;
    const double angle = angles.at(view) / kDegrees;
    return {cx + radius * std::sin(angle), cy - radius * std::cos(angle)};
}

bool RingLayout::cell_at(double x, double y, int& view, int& bin) const {
    const double dx = x - cx, dy = y - cy, radius = std::hypot(dx, dy);
    if (radius < inner_radius || radius >= outer_radius || angles.empty()) return false;
    double angle = std::atan2(dx, -dy) * kDegrees;
    if (angle < 0) angle += 360.0;
    const double half_wedge = 180.0 / angles.size();
    int best = -1;
    double best_distance = 1e300;
    for (std::size_t i = 0; i < angles.size(); ++i) {
        const double d = angle_distance(angle, angles[i]);
        if (d < best_distance) best_distance = d, best = static_cast<int>(i);
    }
    if (best_distance > half_wedge) return false;
    view = best;
    bin = std::min(bins - 1, static_cast<int>((radius - inner_radius) / (outer_radius - inner_radius) * bins));
    return true;
}

int RingLayout::center_image_side() const { return static_cast<int>(std::floor(inner_radius * std::sqrt(2.0) * 0.96)); }

RingLayout make_ring_layout(const RingFigureOptions& options, const HistogramRun& run) {
    if (options.size < 200) throw UsageError("--figure-size must be at least 200");
    if (run.views.empty()) throw UsageError("the ring figure needs at least one view");
    RingLayout layout;
    layout.cx = layout.cy = options.size / 2.0;
    layout.outer_radius = options.size / 2.0 - 40.0;
    layout.inner_radius = 0.5 * layout.outer_radius;
    layout.bins = static_cast<int>(run.views.front().visibility.size());
    if (layout.bins < 1) throw UsageError("the histograms have no bins");
    for (const ViewHistogram& h : run.views) {
        if (static_cast<int>(h.visibility.size()) != layout.bins) throw UsageError("the views have different bin counts");
        double a = std::fmod(h.view.yaw, 360.0);
        layout.angles.push_back(a < 0 ? a + 360.0 : a);
    }
    return layout;
}

CellColorScale make_cell_color_scale(const HistogramRun& run, VisibilityScale scale) {
    CellColorScale s;
    s.scale = scale;
    for (const ViewHistogram& h : run.views) {
        for (double m : h.visibility) s.max_visibility = std::max(s.max_visibility, m);
        for (std::uint64_t c : h.count) s.max_count = std::max(s.max_count, c);
    }
    return s;
}

double visibility_level(double visibility, const CellColorScale& s) {
    if (!(s.max_visibility > 0.0)) return 0.0;
    const double t = std::clamp(visibility / s.max_visibility, 0.0, 1.0);
    return s.scale == VisibilityScale::Linear ? t : std::log10(1.0 + 999.0 * t) / 3.0;
}

Rgb ring_empty_color() { return {0.22f, 0.22f, 0.24f}; }
Rgb figure_background() { return {0.08f, 0.08f, 0.09f}; }

Rgb ring_cell_color(double visibility, std::uint64_t count, const CellColorScale& s) {
    if (count == 0) return ring_empty_color();
    const double brightness =
        s.max_count > 0 ? 0.25 + 0.75 * std::log1p(static_cast<double>(count)) / std::log1p(static_cast<double>(s.max_count))
                        : 1.0;
    return scale(visibility_color(visibility_level(visibility, s)), brightness);
}

RgbImage draw_ring_figure(const HistogramRun& run, const RgbImage& center, const RingFigureOptions& options) {
    const RingLayout layout = make_ring_layout(options, run);
    const CellColorScale color_scale = make_cell_color_scale(run, options.scale);
    const Rgb text{0.92f, 0.92f, 0.92f}, dim{0.65f, 0.65f, 0.68f};
    RgbImage image(options.size + kLegendWidth, options.size, figure_background());

    // Cells, with 3x3 supersampling so the wedge edges are smooth.
    const int x0 = static_cast<int>(layout.cx - layout.outer_radius) - 1, x1 = static_cast<int>(layout.cx + layout.outer_radius) + 2;
    for (int y = x0; y < x1; ++y)
        for (int x = x0; x < x1; ++x) {
            float r = 0, g = 0, b = 0;
            int hits = 0;
            for (int sy = 0; sy < 3; ++sy)
                for (int sx = 0; sx < 3; ++sx) {
                    int view = 0, bin = 0;
                    if (!layout.cell_at(x + (sx + 0.5) / 3.0, y + (sy + 0.5) / 3.0, view, bin)) continue;
                    const ViewHistogram& h = run.views[view];
                    const Rgb c = ring_cell_color(h.visibility[bin], h.count[bin], color_scale);
                    r += c.r, g += c.g, b += c.b, ++hits;
                }
            if (hits) image.blend(x, y, {r / hits, g / hits, b / hits}, hits / 9.0);
        }
    if (center.width() > 0)
        image.paste(center, static_cast<int>(layout.cx - center.width() / 2.0), static_cast<int>(layout.cy - center.height() / 2.0));

    // Angle labels outside the ring.
    const int label_y = static_cast<int>(layout.cy) + 5;
    image.draw_text(static_cast<int>(layout.cx), static_cast<int>(layout.cy - layout.outer_radius) - 10, "yaw 0", 14, dim,
                    TextAlign::Center);
    image.draw_text(static_cast<int>(layout.cx + layout.outer_radius) + 8, label_y, "90", 14, dim, TextAlign::Left);
    image.draw_text(static_cast<int>(layout.cx), static_cast<int>(layout.cy + layout.outer_radius) + 22, "180", 14, dim,
                    TextAlign::Center);
    image.draw_text(static_cast<int>(layout.cx - layout.outer_radius) - 8, label_y, "270", 14, dim, TextAlign::Right);

    // Legend panel.
    const int lx = options.size + 10;
    int ly = 40;
    auto line = [&](const std::string& s, int size, Rgb color) {
        image.draw_text(lx, ly, s, size, color);
        ly += size + 8;
    };
    line("Visibility histograms", 20, text);
    line("dataset: " + options.dataset, 14, text);
    line("TF: " + options.tf_name, 14, text);
    line(std::to_string(run.views.size()) + " views, " + std::to_string(layout.bins) + " bins", 14, text);
    line(std::string("scale: ") + (options.scale == VisibilityScale::Log ? "log" : "linear"), 14, text);
    ly += 6;
    line("view i at angle yaw_i,", 13, dim);
    line("clockwise from the top;", 13, dim);
    line("bins run outward", 13, dim);
    line("(inner = low values)", 13, dim);
    line("brightness: log count", 13, dim);

    // Colour bar: mean visibility / max, top = most visible.
    const int bar_x = lx, bar_w = 28, bar_top = ly + 20, bar_h = std::max(100, options.size - bar_top - 80);
    image.draw_text(lx, bar_top - 8, "mean visibility / max", 13, text);
    for (int y = 0; y < bar_h; ++y) {
        const double level = 1.0 - (y + 0.5) / bar_h;
        image.fill_rect(bar_x, bar_top + y, bar_x + bar_w, bar_top + y + 1, visibility_color(level));
    }
    image.outline_rect(bar_x - 1, bar_top - 1, bar_x + bar_w + 1, bar_top + bar_h + 1, dim);
    const std::vector<double> ticks = options.scale == VisibilityScale::Log
                                          ? std::vector<double>{0.0, 0.001, 0.01, 0.1, 1.0}
                                          : std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0};
    for (double t : ticks) {
        const double level = visibility_level(t, CellColorScale{1.0, 0, options.scale});
        const int y = bar_top + static_cast<int>(std::lround((1.0 - level) * (bar_h - 1)));
        image.fill_rect(bar_x + bar_w, y, bar_x + bar_w + 6, y + 1, text);
        image.draw_text(bar_x + bar_w + 10, y + 5, t == 0.0 ? "0" : format("%g", t), 13, text);
    }
    image.draw_text(lx, bar_top + bar_h + 22, "max = " + format("%.3g", color_scale.max_visibility), 13, text);
    image.fill_rect(lx, bar_top + bar_h + 34, lx + 14, bar_top + bar_h + 48, ring_empty_color());
    image.draw_text(lx + 20, bar_top + bar_h + 46, "no samples", 13, dim);
    return image;
}

}  // namespace vh

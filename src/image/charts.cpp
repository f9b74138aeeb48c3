// Drawing of the histogram and TF charts: axes, ticks, legend, bars and lines on an RgbImage.
#include "image/charts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "image/color_map.hpp"

namespace vh {

namespace {

const Rgb kBackground{1.0f, 1.0f, 1.0f}, kAxis{0.15f, 0.15f, 0.15f}, kGrid{0.88f, 0.88f, 0.9f},
    kInterval{1.0f, 0.93f, 0.6f};

std::string format_tick(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return buffer;
}

// Round tick values covering [lo, hi].
std::vector<double> linear_ticks(double lo, double hi, int target) {
    const double span = hi - lo;
    if (!(span > 0)) return {lo};
    const double raw = span / target, magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * magnitude >= raw) {
            step = m * magnitude;
            break;
        }
    std::vector<double> ticks;
    for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    return ticks;
}

// `below` shifts the x tick labels and the axis label down (room for the TF's colour band).
void draw_axes(RgbImage& image, const ChartFrame& f, const ChartOptions& options, const std::string& x_label,
               int below = 0) {
    // Grid and ticks.
    for (double x : linear_ticks(0.0, 1.0, 10)) {
        const double px = f.x_pixel(x);
        image.draw_line(px, f.top, px, f.bottom, kGrid);
        image.draw_line(px, f.bottom, px, f.bottom + 5, kAxis);
        image.draw_text(static_cast<int>(px), f.bottom + below + 20, format_tick(x), 13, kAxis, TextAlign::Center);
    }
    std::vector<double> y_ticks;
    if (f.log_y) {
        for (double e = std::floor(std::log10(f.y_min)); e <= std::ceil(std::log10(f.y_max)); e += 1.0) {
            const double t = std::pow(10.0, e);
            if (t >= f.y_min * (1 - 1e-9) && t <= f.y_max * (1 + 1e-9)) y_ticks.push_back(t);
        }
    } else {
        y_ticks = linear_ticks(f.y_min, f.y_max, 6);
    }
    for (double y : y_ticks) {
        const double py = f.y_pixel(y);
        image.draw_line(f.left, py, f.right, py, kGrid);
        image.draw_line(f.left - 5, py, f.left, py, kAxis);
        image.draw_text(f.left - 8, static_cast<int>(py) + 5, format_tick(y), 13, kAxis, TextAlign::Right);
    }
    image.draw_line(f.left, f.top, f.left, f.bottom, kAxis, 1.5);
    image.draw_line(f.left, f.bottom, f.right, f.bottom, kAxis, 1.5);
    image.draw_text((f.left + f.right) / 2, f.bottom + below + 42, x_label, 14, kAxis, TextAlign::Center);
    image.draw_text(12, f.top - 12, options.y_label + (f.log_y ? " (log)" : ""), 14, kAxis);
    if (!options.title.empty()) image.draw_text((f.left + f.right) / 2, 28, options.title, 18, kAxis, TextAlign::Center);
}

void draw_interval(RgbImage& image, const ChartFrame& f, const ChartOptions& options, double alpha = 1.0) {
    if (!options.interval) return;
    const auto [x0, x1] = *options.interval;
    const int p0 = static_cast<int>(std::lround(f.x_pixel(std::clamp(x0, 0.0, 1.0))));
    const int p1 = static_cast<int>(std::lround(f.x_pixel(std::clamp(x1, 0.0, 1.0))));
    image.fill_rect(p0, f.top, std::max(p1, p0 + 1), f.bottom, kInterval, alpha);
    const Rgb edge{0.85f, 0.6f, 0.0f};
    for (int y = f.top; y < f.bottom; y += 8) {
        image.draw_line(p0, y, p0, std::min(y + 4, f.bottom), edge);
        image.draw_line(p1, y, p1, std::min(y + 4, f.bottom), edge);
    }
    image.draw_text((p0 + p1) / 2, f.bottom - 8, "interval", 12, edge, TextAlign::Center);
}

void draw_legend(RgbImage& image, const ChartFrame& f, const std::vector<std::string>& labels) {
    int y = f.top + 12;
    int widest = 0;
    for (const auto& l : labels) widest = std::max(widest, text_width(l, 13));
    const int x = f.right - widest - 40;
    if (!labels.empty()) image.fill_rect(x - 8, f.top + 4, f.right - 4, f.top + 12 + 20 * static_cast<int>(labels.size()), kBackground, 0.85);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        image.fill_rect(x, y, x + 20, y + 10, series_color(static_cast<int>(i)));
        image.draw_text(x + 26, y + 10, labels[i], 13, kAxis);
        y += 20;
    }
}

}  // namespace

double ChartFrame::x_pixel(double x) const { return left + x * (right - left); }

double ChartFrame::y_pixel(double y) const {
    double t;
    if (log_y) t = (std::log10(std::max(y, y_min)) - std::log10(y_min)) / (std::log10(y_max) - std::log10(y_min));
    else t = (y - y_min) / (y_max - y_min);
    return bottom - std::clamp(t, 0.0, 1.0) * (bottom - top);
}

ChartFrame make_chart_frame(const std::vector<ChartSeries>& series, const ChartOptions& options) {
    if (options.width < 200 || options.height < 150) throw UsageError("chart size must be at least 200 x 150");
    ChartFrame f;
    f.left = 80, f.top = 50, f.right = options.width - 20, f.bottom = options.height - 60;
    f.log_y = options.log_y;
    double max_value = 0.0, min_positive = INFINITY;
    for (const auto& s : series)
        for (double v : s.values) {
            if (!std::isfinite(v)) continue;
            max_value = std::max(max_value, v);
            if (v > 0) min_positive = std::min(min_positive, v);
        }
    if (f.log_y) {
        if (!(max_value > 0)) max_value = 1.0, min_positive = 0.1;
        f.y_max = std::pow(10.0, std::ceil(std::log10(max_value)));
        f.y_min = std::pow(10.0, std::floor(std::log10(std::max(min_positive, max_value * 1e-8))));
        if (f.y_min >= f.y_max) f.y_min = f.y_max / 10.0;
    } else {
        f.y_min = 0.0;
        f.y_max = max_value > 0 ? max_value * 1.08 : 1.0;
    }
    return f;
}

RgbImage draw_histogram_chart(const std::vector<ChartSeries>& series, const ChartOptions& options) {
    if (series.empty()) throw UsageError("a chart needs at least one histogram");
    const ChartFrame f = make_chart_frame(series, options);
    RgbImage image(options.width, options.height, kBackground);
    draw_interval(image, f, options);
    draw_axes(image, f, options, "normalised value x (bins)");
    const int n = static_cast<int>(series.size());
    for (int s = 0; s < n; ++s) {
        const auto& values = series[s].values;
        const int bins = static_cast<int>(values.size());
        const Rgb color = series_color(s);
        double px_prev = 0, py_prev = 0;
        for (int b = 0; b < bins; ++b) {
            const double v = std::isfinite(values[b]) ? values[b] : 0.0;
            if (options.style == ChartStyle::Bar) {
                const double x0 = f.x_pixel(static_cast<double>(b) / bins), x1 = f.x_pixel(static_cast<double>(b + 1) / bins);
                const double w = (x1 - x0) / n;
                const int bx0 = static_cast<int>(std::lround(x0 + s * w + 0.5)), bx1 = static_cast<int>(std::lround(x0 + (s + 1) * w - 0.5));
                const int top = static_cast<int>(std::lround(f.y_pixel(v)));
                if (v > 0 && (!f.log_y || v >= f.y_min)) image.fill_rect(bx0, top, std::max(bx1, bx0 + 1), f.bottom, color, 0.9);
            } else {
                const double px = f.x_pixel((b + 0.5) / bins);
                const double py = f.y_pixel(f.log_y ? std::max(v, f.y_min) : v);
                if (b > 0) image.draw_line(px_prev, py_prev, px, py, color, 2.0);
                image.fill_disc(px, py, 2.5, color);
                px_prev = px, py_prev = py;
            }
        }
    }
    std::vector<std::string> labels;
    for (const auto& s : series) labels.push_back(s.label);
    draw_legend(image, f, labels);
    return image;
}

RgbImage draw_tf_chart(const TransferFunction& tf, const std::vector<double>& data_counts, double lo, double hi,
                       const ChartOptions& options, int entries) {
    ChartOptions o = options;
    o.log_y = false;
    if (o.y_label == ChartOptions{}.y_label) o.y_label = "opacity";
    ChartFrame f = make_chart_frame({{"", {1.0}}}, o);
    f.y_min = 0.0, f.y_max = 1.0;
    const int band = 24;
    f.bottom -= band + 8;  // the colour band sits below the plot area
    RgbImage image(o.width, o.height, kBackground);
    // Data histogram behind, log-scaled counts normalised to the plot height.
    if (!data_counts.empty()) {
        double max_log = 0.0;
        for (double c : data_counts) max_log = std::max(max_log, std::log1p(std::max(c, 0.0)));
        const int bins = static_cast<int>(data_counts.size());
        for (int b = 0; b < bins && max_log > 0; ++b) {
            const double h = std::log1p(std::max(data_counts[b], 0.0)) / max_log;
            const int x0 = static_cast<int>(std::lround(f.x_pixel(static_cast<double>(b) / bins)));
            const int x1 = static_cast<int>(std::lround(f.x_pixel(static_cast<double>(b + 1) / bins)));
            image.fill_rect(x0, static_cast<int>(std::lround(f.y_pixel(h))), std::max(x1, x0 + 1), f.bottom,
                            {0.78f, 0.78f, 0.8f});
        }
    }
    draw_interval(image, f, o, 0.5);
    draw_axes(image, f, o, "normalised value x", band + 6);
    // Colour band under the axis: the TF colour at full strength.
    for (int px = f.left; px < f.right; ++px) {
        const double x = (px + 0.5 - f.left) / (f.right - f.left);
        const auto rgb = sample_color(tf, x, lo, hi);
        image.fill_rect(px, f.bottom + 3, px + 1, f.bottom + 3 + band,
                        {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2])});
    }
    // Opacity curve from the sampled table, as a line through the entry centres.
    const TfTable table = sample_table(tf, entries, lo, hi);
    double px_prev = 0, py_prev = 0;
    for (int i = 0; i < entries; ++i) {
        const double px = f.x_pixel((i + 0.5) / entries), py = f.y_pixel(table.alpha[i]);
        if (i > 0) image.draw_line(px_prev, py_prev, px, py, kAxis, 2.0);
        px_prev = px, py_prev = py;
    }
    std::vector<std::string> legend{"opacity"};
    if (!data_counts.empty()) legend.push_back("data histogram (log count)");
    int y = f.top + 12;
    const int x = f.right - 230;
    image.fill_rect(x - 8, f.top + 4, f.right - 4, f.top + 12 + 20 * static_cast<int>(legend.size()), kBackground, 0.85);
    image.fill_rect(x, y, x + 20, y + 3, kAxis);
    image.draw_text(x + 26, y + 6, legend[0], 13, kAxis);
    if (legend.size() > 1) {
        y += 20;
        image.fill_rect(x, y - 4, x + 20, y + 6, {0.78f, 0.78f, 0.8f});
        image.draw_text(x + 26, y + 6, legend[1], 13, kAxis);
    }
    return image;
}

}  // namespace vh

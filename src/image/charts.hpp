// Charts written as PNG: histograms (bar or line, several overlaid) and a TF plot (opacity over a colour band).
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "image/image.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

enum class ChartStyle { Bar, Line };

struct ChartSeries {
    std::string label;
    std::vector<double> values;  // one per bin; bins cover normalised values [0, 1] evenly
};

struct ChartOptions {
    int width = 960, height = 540;
    std::string title;
    std::string y_label = "mean visibility";
    bool log_y = false;
    ChartStyle style = ChartStyle::Bar;
    std::optional<std::pair<double, double>> interval;  // normalised [x0, x1] to mark
};

// The plot area of a chart: where x in [0,1] and the y range map to pixels (for tests and overlays).
struct ChartFrame {
    int left = 0, top = 0, right = 0, bottom = 0;  // pixels; the plot area is [left, right) x [top, bottom)
    double y_min = 0.0, y_max = 1.0;
    bool log_y = false;
    double x_pixel(double x) const;
    double y_pixel(double y) const;
};
ChartFrame make_chart_frame(const std::vector<ChartSeries>& series, const ChartOptions& options);

// Bars (side by side within each bin) or lines through the bin centres, with axes, legend and interval band.
RgbImage draw_histogram_chart(const std::vector<ChartSeries>& series, const ChartOptions& options);

// The TF's opacity curve (sampled at `entries` entries) above a band of its colour, and behind it the data
// histogram (`data_counts`, may be empty), log-scaled, in grey.
RgbImage draw_tf_chart(const TransferFunction& tf, const std::vector<double>& data_counts, double lo, double hi,
                       const ChartOptions& options, int entries = 256);

}  // namespace vh

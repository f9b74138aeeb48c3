// The sweep figure: a rendering in the centre and one visibility histogram per view on a ring around it.
#pragma once
#include <cstdint>
#include <string>

#include "image/image.hpp"
#include "io/histogram_json.hpp"

namespace vh {

enum class VisibilityScale { Log, Linear };

struct RingFigureOptions {
    int size = 1000;  // side of the square ring area in pixels; the legend panel is added to the right
    VisibilityScale scale = VisibilityScale::Log;
    std::string dataset;  // labels
    std::string tf_name;
};

// Geometry of the ring: view i's wedge is centred at angle yaw_i (degrees clockwise from the top) and spans 360/V;
// bin b occupies radii [inner + b w, inner + (b+1) w), w = (outer - inner) / B.
struct RingLayout {
    double cx = 0.0, cy = 0.0;
    double inner_radius = 0.0, outer_radius = 0.0;
    int bins = 0;
    std::vector<double> angles;  // per view, degrees

    // Pixel coordinates of the centre of cell (view, bin).
    std::pair<double, double> cell_center(int view, int bin) const;
    // The cell containing point (x, y); false outside the ring.
    bool cell_at(double x, double y, int& view, int& bin) const;
    // Side of the largest square centred in the inner circle (the centre rendering's size).
    int center_image_side() const;
};
RingLayout make_ring_layout(const RingFigureOptions& options, const HistogramRun& run);

// How a cell's colour follows from its mean visibility and count.
struct CellColorScale {
    double max_visibility = 0.0;   // the maximum M over all displayed histograms
    std::uint64_t max_count = 0;   // the maximum C
    VisibilityScale scale = VisibilityScale::Log;
};
CellColorScale make_cell_color_scale(const HistogramRun& run, VisibilityScale scale);
// M / max mapped to [0, 1]: linear, or log10(1 + 999 M/max) / 3 (three decades).
double visibility_level(double visibility, const CellColorScale& scale);
// visibility_color(level), dimmed by the count: brightness 0.25 + 0.75 log(1+C)/log(1+Cmax); empty bins are grey.
Rgb ring_cell_color(double visibility, std::uint64_t count, const CellColorScale& scale);
// The colour of cells with no samples, and of the figure's background.
Rgb ring_empty_color();
Rgb figure_background();

// The whole figure; `center` (may be empty) is pasted centred in the ring.
RgbImage draw_ring_figure(const HistogramRun& run, const RgbImage& center, const RingFigureOptions& options);

}  // namespace vh

// The studio's linked views, on the CPU: per pixel of a view, the visibility each histogram bin adds along that
// pixel's ray (hover a bin: where its samples are visible), and one ray's samples (click a pixel: the bins along it).
// Same geometry, sampling, classification and compositing as the CPU reference (render/cpu_reference.hpp), so the
// pixels' sums over the histogram's own ray grid are the view's S_b.
#pragma once
#include <optional>
#include <utility>
#include <vector>

#include "core/histogram_types.hpp"
#include "core/tf_table.hpp"
#include "core/volume.hpp"

namespace vh::serve {

struct RayBins {
    int width = 0, height = 0, bins = 0;
    // visibility[(b * height + y) * width + x]: bin b's S_b along the ray of pixel (x, y), rows from the top as in
    // the rendering.
    std::vector<double> visibility;
};

// `size`: the rendering's W x H rays (the bounding sphere fits the smaller side, render/render_settings.hpp);
// nullopt: the histogram's own grid (settings.ray_spacing). The TF is `table` (one row), sampled over the settings'
// value range; early termination as settings.ert.
RayBins ray_bins(const Volume& volume, const TfTable& table, const HistogramSettings& settings, const View& view,
                 std::optional<std::pair<int, int>> size, int threads = 2);

struct RaySample {
    int k = 0;              // slice index
    double value = 0.0;     // f at the sample
    int bin = 0;
    double alpha = 0.0;     // corrected opacity
    double transmittance = 0.0;  // T before the sample
    double visibility = 0.0;     // T * alpha
};
// The samples inside the box along pixel (x, y)'s ray (rows from the top), in order.
std::vector<RaySample> ray_samples(const Volume& volume, const TfTable& table, const HistogramSettings& settings,
                                   const View& view, std::optional<std::pair<int, int>> size, int x, int y);

}  // namespace vh::serve

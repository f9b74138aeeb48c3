// VTK's piecewise-function segments (midpoint, sharpness) sampled as vtkPiecewiseFunction::GetTable does; shared by
// the ParaView and Slicer importers (see tf_import.hpp).
#include <algorithm>
#include <cmath>

#include "tf/tf_import.hpp"

namespace vh::tf_detail {

double vtk_segment_value(double y0, double y1, double midpoint, double sharpness, double t) {
    // Move the midpoint, linearly on each side.
    double s = t < midpoint ? 0.5 * t / midpoint : 0.5 + 0.5 * (t - midpoint) / (1.0 - midpoint);
    if (sharpness > 0.99) return s < 0.5 ? y0 : y1;
    if (sharpness < 0.01) return (1.0 - s) * y0 + s * y1;
    // A Hermite curve whose tangents shrink as the sharpness grows.
    if (s < 0.5) s = 0.5 * std::pow(s * 2.0, 1.0 + 10.0 * sharpness);
    else if (s > 0.5) s = 1.0 - 0.5 * std::pow((1.0 - s) * 2.0, 1.0 + 10.0 * sharpness);
    const double ss = s * s, sss = ss * s;
    const double h1 = 2 * sss - 3 * ss + 1, h2 = -2 * sss + 3 * ss, h3 = sss - 2 * ss + s, h4 = sss - ss;
    const double tangent = (1.0 - sharpness) * (y1 - y0);
    const double v = h1 * y0 + h2 * y1 + h3 * tangent + h4 * tangent;
    return std::clamp(v, std::min(y0, y1), std::max(y0, y1));
}

void add_vtk_opacity_nodes(TransferFunction& tf, const std::vector<std::array<double, 4>>& nodes) {
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const auto& [x, y, mid, sharp] = nodes[i];
        tf.opacity.push_back({x, y});
        if (i + 1 == nodes.size()) break;
        const auto& next = nodes[i + 1];
        const bool linear = std::fabs(mid - 0.5) < 1e-12 && sharp < 0.01;
        if (linear || next[0] <= x) continue;
        // vtkPiecewiseFunction clamps the midpoint to (0, 1) exclusive; so do we.
        const double m = std::clamp(mid, 1e-5, 1.0 - 1e-5);
        if (sharp > 0.99) {  // a step at the (moved) midpoint
            const double xs = x + m * (next[0] - x);
            tf.opacity.push_back({xs, y});
            tf.opacity.push_back({xs, next[1]});
            continue;
        }
        for (int k = 1; k < kVtkSubdivisions; ++k) {
            const double t = static_cast<double>(k) / kVtkSubdivisions;
            tf.opacity.push_back({x + t * (next[0] - x), vtk_segment_value(y, next[1], m, sharp, t)});
        }
    }
}

}  // namespace vh::tf_detail

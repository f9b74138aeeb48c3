// Settings of emission-absorption volume rendering and the colour/opacity table the CPU and OpenCL renderers share.
#pragma once
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "core/volume.hpp"
#include "core/histogram_types.hpp"
#include "render/view_geometry.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

// Blinn-Phong with a headlight: colour * (ambient + diffuse |n.l|) + specular |n.h|^shininess.
struct ShadingParams {
    double ambient = 0.3;
    double diffuse = 0.7;
    double specular = 0.3;
    double shininess = 24.0;
};

struct RenderSettings {
    double step = 1.0;         // in units of min spacing, as in HistogramSettings
    double ray_spacing = 1.0;  // in units of min spacing; ignored when `size` is set
    int tf_entries = 256;
    Interpolation interpolation = Interpolation::Trilinear;
    std::optional<std::pair<double, double>> range;  // value range; default the volume's min/max
    std::optional<std::pair<int, int>> size;         // image W x H; the bounding sphere then fits the smaller side
    std::array<double, 3> background{0.0, 0.0, 0.0};
    bool shading = false;
    ShadingParams shading_params;
    // An exact opacity table replacing the TF's opacity points: one row, or one row per slice index k (the depth
    // TFs of `optimize --method heuristic`; row min(k, rows-1)). Colour still comes from the TF.
    std::optional<TfTable> opacity_table;
};

// Throws UsageError naming the option.
void validate(const RenderSettings& settings);

// The ray grid for rendering (docs/semantics.md, Geometry): W = H = ceil(2r/h) by default; with `size`, W x H rays at spacing 2r/min(W,H).
ViewGeometry make_render_geometry(const Volume& volume, const View& view, const RenderSettings& settings);

// Per TF entry: the colour at the entry centre, the opacity corrected for the step (docs/semantics.md, Opacity correction) and 1 - that opacity;
// alpha and transparency have `rows` rows of N entries (row min(k, rows-1) for slice index k).
struct RenderTable {
    std::vector<std::array<double, 3>> rgb;
    std::vector<double> alpha;
    std::vector<double> transparency;
    int rows = 1;
};
RenderTable make_render_table(const TransferFunction& tf, const RenderSettings& settings, double lo, double hi);

// The value range a render uses: settings.range or the volume's min/max.
std::pair<double, double> render_value_range(const Volume& volume, const RenderSettings& settings);

}  // namespace vh

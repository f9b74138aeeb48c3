// Validation, ray grid and colour table of the volume renderers.
#include "render/render_settings.hpp"

#include <cmath>

#include "core/error.hpp"
#include "render/cpu_reference.hpp"

namespace vh {

void validate(const RenderSettings& s) {
    if (!std::isfinite(s.step) || s.step <= 0.0) throw UsageError("--step must be a positive number");
    if (!std::isfinite(s.ray_spacing) || s.ray_spacing <= 0.0) throw UsageError("--ray-spacing must be a positive number");
    if (s.tf_entries < 1 || s.tf_entries > 65536)
        throw UsageError("--tf-entries must be in 1..65536, got " + std::to_string(s.tf_entries));
    if (s.size && (s.size->first < 1 || s.size->second < 1 || s.size->first > 16384 || s.size->second > 16384))
        throw UsageError("--size W H must be in 1..16384");
    for (double c : s.background)
        if (!std::isfinite(c) || c < 0.0 || c > 1.0) throw UsageError("--background components must be in [0, 1]");
    if (s.range) {
        const auto [lo, hi] = *s.range;
        if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo) throw UsageError("--range LO HI needs finite LO <= HI");
    }
}

ViewGeometry make_render_geometry(const Volume& volume, const View& view, const RenderSettings& settings) {
    ViewGeometry g = make_view_geometry(volume, view, settings.step, settings.ray_spacing);
    if (settings.size) {
        g.width = settings.size->first;
        g.height = settings.size->second;
        g.ray_spacing = 2.0 * g.radius / std::min(g.width, g.height);
    }
    return g;
}

RenderTable make_render_table(const TransferFunction& tf, const RenderSettings& settings, double lo, double hi) {
    const int n = settings.tf_entries;
    const TfTable table = settings.opacity_table ? *settings.opacity_table : sample_table(tf, n, lo, hi);
    validate(table, "transfer function");
    if (table.entries != n)
        throw UsageError("the opacity table has " + std::to_string(table.entries) + " entries, --tf-entries is " +
                         std::to_string(n));
    if (table.row_kind == TfRows::PerView && table.rows > 1)
        throw UsageError("a per-view opacity table renders one view at a time: it has no rows per slice");
    const std::vector<double> pairs = corrected_tf_pairs(table, settings.step);
    RenderTable out;
    out.rows = table.row_kind == TfRows::PerSlice ? table.rows : 1;
    out.rgb.resize(n);
    out.alpha.resize(static_cast<std::size_t>(out.rows) * n);
    out.transparency.resize(out.alpha.size());
    for (int i = 0; i < n; ++i) out.rgb[i] = sample_color(tf, (i + 0.5) / n, lo, hi);
    for (std::size_t i = 0; i < out.alpha.size(); ++i) {
        out.alpha[i] = pairs[2 * i];
        out.transparency[i] = pairs[2 * i + 1];
    }
    return out;
}

std::pair<double, double> render_value_range(const Volume& volume, const RenderSettings& settings) {
    return settings.range ? *settings.range : volume.min_max();
}

}  // namespace vh

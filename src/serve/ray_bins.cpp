// Per-pixel bin visibility and one ray's samples for the studio's linked views (see ray_bins.hpp).
#include "serve/ray_bins.hpp"

#include <algorithm>
#include <thread>

#include "core/error.hpp"
#include "render/cpu_reference.hpp"
#include "render/render_settings.hpp"
#include "render/sample_rule.hpp"
#include "render/view_geometry.hpp"

namespace vh::serve {

namespace {

ViewGeometry geometry_for(const Volume& volume, const HistogramSettings& settings, const View& view,
                          std::optional<std::pair<int, int>> size) {
    RenderSettings r;
    r.step = settings.step;
    r.ray_spacing = settings.ray_spacing;
    r.size = size;
    return make_render_geometry(volume, view, r);
}

// Marches ray (a, b), calling visit(sample) for each sample inside the box (counted samples included, with zero
// visibility after termination), exactly as reference_histogram composites.
template <typename Visit>
void march(const Volume& volume, const SampleGrid& grid, const ViewGeometry& g, const ValueClassifier& classifier,
           const TfTable& table, const HistogramSettings& settings, int a, int b, Visit&& visit) {
    double transmittance = 1.0;
    bool terminated = false;
    for (int k = 0; k < g.samples_per_ray; ++k) {
        const std::array<double, 3> c = grid.position(a, b, k);
        if (!grid.inside(c)) continue;
        RaySample s;
        s.k = k;
        s.value = reference_sample_voxel(volume, c, settings.interpolation);
        s.bin = classifier.cell(s.value, settings.bins);
        s.transmittance = transmittance;
        if (!terminated && settings.ert > 0.0 && transmittance < settings.ert) terminated = true;
        if (!terminated) {
            const int entry = classifier.cell(s.value, settings.tf_entries);
            const int row = table.row_kind == TfRows::PerSlice ? std::min(k, table.rows - 1) : 0;
            s.alpha = corrected_opacity(table.at(row, entry), settings.step);
            s.visibility = transmittance * s.alpha;
            transmittance *= 1.0 - s.alpha;
        }
        visit(s);
    }
}

void check_table(const TfTable& table, const HistogramSettings& settings) {
    validate(settings);
    if (table.entries != settings.tf_entries)
        throw UsageError("TF table has " + std::to_string(table.entries) + " entries, settings ask for " +
                         std::to_string(settings.tf_entries));
}

}  // namespace

RayBins ray_bins(const Volume& volume, const TfTable& table, const HistogramSettings& settings, const View& view,
                 std::optional<std::pair<int, int>> size, int threads) {
    check_table(table, settings);
    const ViewGeometry g = geometry_for(volume, settings, view, size);
    const SampleGrid grid(g, volume);
    const auto [lo, hi] = value_range(volume, settings);
    const ValueClassifier classifier(lo, hi);
    RayBins out;
    out.width = g.width;
    out.height = g.height;
    out.bins = settings.bins;
    const std::size_t plane = static_cast<std::size_t>(g.width) * g.height;
    out.visibility.assign(plane * settings.bins, 0.0);
    auto run_row = [&](int b) {
        const std::size_t row = static_cast<std::size_t>(g.height - 1 - b) * g.width;
        for (int a = 0; a < g.width; ++a)
            march(volume, grid, g, classifier, table, settings, a, b, [&](const RaySample& s) {
                out.visibility[s.bin * plane + row + a] += s.visibility;
            });
    };
    const int workers = std::max(1, std::min(threads, g.height));
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
        pool.emplace_back([&, w] {
            for (int b = w; b < g.height; b += workers) run_row(b);
        });
    for (auto& t : pool) t.join();
    return out;
}

std::vector<RaySample> ray_samples(const Volume& volume, const TfTable& table, const HistogramSettings& settings,
                                   const View& view, std::optional<std::pair<int, int>> size, int x, int y) {
    check_table(table, settings);
    const ViewGeometry g = geometry_for(volume, settings, view, size);
    if (x < 0 || y < 0 || x >= g.width || y >= g.height)
        throw UsageError("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                         std::to_string(g.width) + "x" + std::to_string(g.height) + " image");
    const SampleGrid grid(g, volume);
    const auto [lo, hi] = value_range(volume, settings);
    const ValueClassifier classifier(lo, hi);
    std::vector<RaySample> out;
    march(volume, grid, g, classifier, table, settings, x, g.height - 1 - y, [&](const RaySample& s) { out.push_back(s); });
    return out;
}

}  // namespace vh::serve

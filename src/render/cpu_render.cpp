// Sample-by-sample double-precision rendering, sharing the ray grid and opacity correction of the histograms.
#include "render/cpu_render.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "render/cpu_reference.hpp"

namespace vh {

namespace {

// Blinn-Phong with the light at the eye (orthographic: h = l = -d); unshaded where the gradient vanishes.
std::array<double, 3> shade(const std::array<double, 3>& rgb, const glm::dvec3& gradient, const glm::dvec3& direction,
                            const ShadingParams& p) {
    const double length = glm::length(gradient);
    if (!(length > 0.0)) {
        const double k = p.ambient + p.diffuse;
        return {rgb[0] * k, rgb[1] * k, rgb[2] * k};
    }
    const double cosine = std::abs(glm::dot(gradient / length, -direction));
    const double diffuse = p.ambient + p.diffuse * cosine;
    const double specular = p.specular * std::pow(cosine, p.shininess);
    return {rgb[0] * diffuse + specular, rgb[1] * diffuse + specular, rgb[2] * diffuse + specular};
}

}  // namespace

RgbImage cpu_render(const Volume& volume, const TransferFunction& tf, const RenderSettings& settings, const View& view,
                    int threads) {
    validate(settings);
    const ViewGeometry g = make_render_geometry(volume, view, settings);
    const auto [lo, hi] = render_value_range(volume, settings);
    const RenderTable table = make_render_table(tf, settings, lo, hi);
    const int entries = settings.tf_entries;
    RgbImage image(g.width, g.height);

    auto sample = [&](const glm::dvec3& p) { return reference_sample(volume, p.x, p.y, p.z, settings.interpolation); };
    auto render_row = [&](int b) {
        for (int a = 0; a < g.width; ++a) {
            double transmittance = 1.0;
            std::array<double, 3> color{0.0, 0.0, 0.0};
            for (int k = 0; k < g.samples_per_ray; ++k) {
                const glm::dvec3 p = g.sample_position(a, b, k);
                if (!g.inside_box(p)) continue;
                const double f = sample(p);
                const double te = hi > lo ? (f - lo) * entries / (hi - lo) : 0.0;
                const int entry = std::clamp(static_cast<int>(std::floor(te)), 0, entries - 1);
                const std::size_t row_entry = static_cast<std::size_t>(std::min(k, table.rows - 1)) * entries + entry;
                const double alpha = table.alpha[row_entry];
                if (alpha == 0.0) continue;
                std::array<double, 3> rgb = table.rgb[entry];
                if (settings.shading) {
                    glm::dvec3 gradient;
                    for (int axis = 0; axis < 3; ++axis) {
                        glm::dvec3 offset(0.0);
                        offset[axis] = volume.spacing[axis];
                        gradient[axis] = (sample(p + offset) - sample(p - offset)) / (2.0 * volume.spacing[axis]);
                    }
                    rgb = shade(rgb, gradient, g.direction, settings.shading_params);
                }
                const double weight = transmittance * alpha;
                for (int c = 0; c < 3; ++c) color[c] += weight * rgb[c];
                transmittance *= table.transparency[row_entry];
            }
            for (int c = 0; c < 3; ++c) color[c] += transmittance * settings.background[c];
            image.set(a, g.height - 1 - b, {static_cast<float>(color[0]), static_cast<float>(color[1]),
                                            static_cast<float>(color[2])});
        }
    };
    const int workers = std::max(1, std::min(threads, g.height));
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
        pool.emplace_back([&, w] {
            for (int b = w; b < g.height; b += workers) render_row(b);
        });
    for (auto& t : pool) t.join();
    return image;
}

}  // namespace vh

// Builds the orthographic ray grid for one view.
#include "render/view_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace vh {

namespace {

// sin and cos of an angle in degrees, exact at multiples of 90 degrees so that axis views sample exactly the
// positions the definition names (otherwise cos(90°) = 6e-17 moves nearest-neighbour ties differently per implementation).
std::pair<double, double> sin_cos_degrees(double degrees) {
    double reduced = std::fmod(degrees, 360.0);
    if (reduced < 0) reduced += 360.0;
    if (reduced == 0.0) return {0.0, 1.0};
    if (reduced == 90.0) return {1.0, 0.0};
    if (reduced == 180.0) return {0.0, -1.0};
    if (reduced == 270.0) return {-1.0, 0.0};
    const double radians = reduced * std::numbers::pi / 180.0;
    return {std::sin(radians), std::cos(radians)};
}

}  // namespace

glm::dmat3 view_rotation(double yaw_degrees, double pitch_degrees) {
    const auto [st, ct] = sin_cos_degrees(yaw_degrees);
    const auto [sp, cp] = sin_cos_degrees(pitch_degrees);
    // glm matrices are column-major: m[col][row].
    glm::dmat3 ry(1.0), rx(1.0);
    ry[0][0] = ct;  ry[2][0] = st;
    ry[0][2] = -st; ry[2][2] = ct;
    rx[1][1] = cp;  rx[2][1] = -sp;
    rx[1][2] = sp;  rx[2][2] = cp;
    return ry * rx;
}

ViewGeometry make_view_geometry(const Volume& volume, const View& view, double step, double ray_spacing) {
    ViewGeometry g;
    g.extent = glm::dvec3(volume.dims[0] * volume.spacing[0], volume.dims[1] * volume.spacing[1],
                          volume.dims[2] * volume.spacing[2]);
    const glm::dmat3 r = view_rotation(view.yaw, view.pitch);
    g.direction = r * glm::dvec3(0, 0, 1);
    g.axis_u = r * glm::dvec3(1, 0, 0);
    g.axis_v = r * glm::dvec3(0, 1, 0);
    g.radius = glm::length(g.extent) / 2.0;
    g.reference_step = std::min({volume.spacing[0], volume.spacing[1], volume.spacing[2]});
    g.ray_spacing = ray_spacing * g.reference_step;
    g.step = step * g.reference_step;
    const double rays = std::ceil(2.0 * g.radius / g.ray_spacing);
    const double samples = std::ceil(2.0 * g.radius / g.step);
    if (!(rays >= 1.0 && rays <= 65536.0))
        throw UsageError("ray spacing " + std::to_string(ray_spacing) + " gives an image of " + std::to_string(rays) +
                         " rays per side (at most 65536)");
    if (!(samples >= 1.0 && samples <= double(1 << 24)))
        throw UsageError("step " + std::to_string(step) + " gives " + std::to_string(samples) +
                         " samples per ray (at most 2^24)");
    g.width = g.height = static_cast<int>(rays);
    g.samples_per_ray = static_cast<int>(samples);
    return g;
}

glm::dvec3 ViewGeometry::ray_origin(int a, int b) const {
    return ((a + 0.5) - width / 2.0) * ray_spacing * axis_u + ((b + 0.5) - height / 2.0) * ray_spacing * axis_v -
           radius * direction;
}

glm::dvec3 ViewGeometry::sample_position(int a, int b, int k) const {
    return ray_origin(a, b) + (k + 0.5) * step * direction;
}

bool ViewGeometry::inside_box(const glm::dvec3& p) const {
    const glm::dvec3 half = extent / 2.0;
    return p.x >= -half.x && p.x <= half.x && p.y >= -half.y && p.y <= half.y && p.z >= -half.z && p.z <= half.z;
}

}  // namespace vh

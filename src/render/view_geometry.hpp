// Orthographic view geometry of docs/semantics.md, Geometry: ray grid, ray origins, sample spacing, computed in double on the host.
#pragma once
#include <array>
#include <cstdint>

#include <glm/glm.hpp>

#include "core/volume.hpp"
#include "core/histogram_types.hpp"

namespace vh {

struct ViewGeometry {
    glm::dvec3 extent{0.0};     // E = dims * spacing; the box is [-E/2, E/2]
    glm::dvec3 direction{0.0};  // d = R (0,0,1)
    glm::dvec3 axis_u{0.0};     // u = R (1,0,0)
    glm::dvec3 axis_v{0.0};     // v = R (0,1,0)
    double radius = 0.0;        // r = |E|/2
    double ray_spacing = 0.0;   // h (world units)
    double step = 0.0;          // Δ (world units)
    double reference_step = 0.0;  // Δ0 = min spacing
    int width = 0;              // W = H = ceil(2r/h)
    int height = 0;
    int samples_per_ray = 0;    // K = ceil(2r/Δ)

    // o(a,b) = ((a+½) - W/2) h u + ((b+½) - H/2) h v - r d
    glm::dvec3 ray_origin(int a, int b) const;
    glm::dvec3 sample_position(int a, int b, int k) const;
    bool inside_box(const glm::dvec3& p) const;
};

// R = Ry(yaw) Rx(pitch), degrees.
glm::dmat3 view_rotation(double yaw_degrees, double pitch_degrees);
// Throws UsageError if the grid would be absurd (more than 2^31 rays or samples per ray).
ViewGeometry make_view_geometry(const Volume& volume, const View& view, double step, double ray_spacing);

}  // namespace vh

// World-space ray grids to the voxel-space VhView the kernels read.
#include "render/kernel_view.hpp"

namespace vh {

namespace {

void split(const glm::dvec3& value, float hi[4], float lo[4]) {
    for (int a = 0; a < 3; ++a) {
        // volatile: GCC 12 at -O3 folded double(float(x)) back to x here, so lo was always 0 and the kernels'
        // positions had float precision (~1e-6 voxel) instead of 48 bits (found by the ExactTies tests).
        const volatile float rounded = static_cast<float>(value[a]);
        hi[a] = rounded;
        lo[a] = static_cast<float>(value[a] - static_cast<double>(rounded));
    }
    hi[3] = lo[3] = 0.0f;
}

glm::dvec3 to_voxel_point(const glm::dvec3& p, const Volume& volume) {
    glm::dvec3 c;
    for (int a = 0; a < 3; ++a) c[a] = p[a] / volume.spacing[a] + volume.dims[a] / 2.0 - 0.5;
    return c;
}

glm::dvec3 to_voxel_vector(const glm::dvec3& v, const Volume& volume) {
    glm::dvec3 c;
    for (int a = 0; a < 3; ++a) c[a] = v[a] / volume.spacing[a];
    return c;
}

}  // namespace

VhView kernel_view(const ViewGeometry& g, const Volume& volume, int view_index) {
    VhView view{};
    split(to_voxel_point(g.ray_origin(0, 0), volume), view.origin, view.origin_lo);
    split(to_voxel_vector(g.ray_spacing * g.axis_u, volume), view.axis_u, view.axis_u_lo);
    split(to_voxel_vector(g.ray_spacing * g.axis_v, volume), view.axis_v, view.axis_v_lo);
    split(to_voxel_vector(g.step * g.direction, volume), view.step, view.step_lo);
    view.view_index = view_index;
    return view;
}

}  // namespace vh

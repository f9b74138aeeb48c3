// kernel_view's hi/lo split: every vector of VhView is hi = float(x) and lo = float(x - hi), so hi + lo carries ~48
// bits of x. Guards the GCC 12 -O3 miscompilation that made lo 0 for the vectorized axes (see src/render/kernel_view.cpp).
#include <cmath>

#include <gtest/gtest.h>

#include "render/kernel_view.hpp"
#include "render/view_geometry.hpp"

namespace vh {
namespace {

Volume empty_volume() {
    Volume v;
    v.path = "<geometry only>";
    v.dims = {37, 29, 41};
    v.spacing = {3.2000000476837158, 0.5, 1.1};  // float32-stored 3.2 (NIfTI, MetaImage)
    v.type = VoxelType::UInt8;
    return v;
}

// x split into hi + lo must equal the independent double evaluation to within the rounding of lo (2^-24 |x - hi|),
// with hi the float nearest to x, and lo exactly float(x - double(hi)) on every axis.
void expect_split(const float hi[4], const float lo[4], const glm::dvec3& x, const char* what) {
    for (int a = 0; a < 3; ++a) {
        SCOPED_TRACE(std::string(what) + " axis " + std::to_string(a));
        EXPECT_EQ(hi[a], static_cast<float>(x[a]));
        EXPECT_EQ(lo[a], static_cast<float>(x[a] - static_cast<double>(static_cast<float>(x[a]))));
        EXPECT_LE(std::abs(static_cast<double>(hi[a]) + static_cast<double>(lo[a]) - x[a]),
                  std::ldexp(std::abs(x[a]), -46) + 1e-300);
    }
    EXPECT_EQ(hi[3], 0.0f);
    EXPECT_EQ(lo[3], 0.0f);
}

TEST(KernelView, LoHalfIsTheRoundingError) {
    const Volume volume = empty_volume();
    const ViewGeometry g = make_view_geometry(volume, View{31.0, 17.0}, 0.987654, 0.7);
    const VhView view = kernel_view(g, volume, 3);
    glm::dvec3 origin, u, v, step;
    const glm::dvec3 o = g.ray_origin(0, 0);
    for (int a = 0; a < 3; ++a) {
        origin[a] = o[a] / volume.spacing[a] + volume.dims[a] / 2.0 - 0.5;
        u[a] = g.ray_spacing * g.axis_u[a] / volume.spacing[a];
        v[a] = g.ray_spacing * g.axis_v[a] / volume.spacing[a];
        step[a] = g.step * g.direction[a] / volume.spacing[a];
    }
    expect_split(view.origin, view.origin_lo, origin, "origin");
    expect_split(view.axis_u, view.axis_u_lo, u, "axis_u");
    expect_split(view.axis_v, view.axis_v_lo, v, "axis_v");
    expect_split(view.step, view.step_lo, step, "step");
    EXPECT_EQ(view.view_index, 3);
    // The oblique view makes every component non-representable in float: a lo of 0 would be the miscompilation.
    int nonzero_lo = 0;
    for (int a = 0; a < 3; ++a) nonzero_lo += (view.origin_lo[a] != 0.0f) + (view.step_lo[a] != 0.0f);
    EXPECT_EQ(nonzero_lo, 6);
}

}  // namespace
}  // namespace vh

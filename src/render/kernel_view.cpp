// World-space ray grids to the voxel-space VhView the kernels read.
#include "render/kernel_view.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace vh {

namespace {

void split(const glm::dvec3& value, float hi[4], float lo[4]) {
    for (int a = 0; a < 3; ++a) {
        // volatile: a GCC 12.2 wrong-code bug. At -O3 the SLP vectorizer packs axes 0 and 1 into one
        // vector(2) double; a later fold then rewrites the vector round trip (vector double)(vector float)v to v,
        // so lo = v - v = 0 for those axes (objdump: cvtpd2ps for hi, then `subpd %xmm0,%xmm0`), while the scalar
        // axis 2 keeps cvtsd2ss/cvtss2sd and is right. Not excess precision or FP contraction (-ffp-contract=off
        // changes nothing); -O2 and -fno-tree-slp-vectorize are right, and so is clang. The kernels then had float
        // positions (~1e-6 voxel) instead of ~48 bits (found by ExactTies; KernelView.LoHalfIsTheRoundingError
        // checks the split directly). The volatile load keeps the two halves from being vectorized together.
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

VhLaunch sampling_launch(const Volume& volume, const ViewGeometry& g, const HistogramSettings& settings,
                         std::pair<double, double> range, double fixed_scale) {
    const auto [lo, hi] = range;
    VhLaunch launch{};
    for (int a = 0; a < 3; ++a) launch.dims[a] = static_cast<vh_int>(volume.dims[a]);
    launch.value_lo = static_cast<float>(lo);
    launch.value_span = static_cast<float>(hi - lo);
    launch.ert = static_cast<float>(settings.ert);
    launch.fixed_scale = static_cast<float>(fixed_scale);
    launch.width = g.width;
    launch.height = g.height;
    launch.samples = g.samples_per_ray;
    launch.bins = settings.bins;
    launch.entries = settings.tf_entries;
    launch.tf_rows = 1;
    launch.tf_row_kind = VH_TF_SINGLE;
    launch.bin_shift = -1;
    if (settings.tf_entries % settings.bins == 0) {
        const int ratio = settings.tf_entries / settings.bins;
        if ((ratio & (ratio - 1)) == 0) launch.bin_shift = std::countr_zero(static_cast<unsigned>(ratio));
    }
    return launch;
}

int fixed_bits_for(const ViewGeometry& g, int max_bits) {
    const double rays = static_cast<double>(g.width) * g.height;
    return std::min(max_bits, 62 - static_cast<int>(std::ceil(std::log2(rays + 1.0))) - 1);
}

}  // namespace vh

// The kernels' sampling and classification rule on the host (see sample_rule.hpp).
#include "render/sample_rule.hpp"

#include <algorithm>
#include <cmath>

#include "render/kernel_view.hpp"

namespace vh {

namespace {
std::array<double, 3> pair_value(const float hi[4], const float lo[4]) {
    return {static_cast<double>(hi[0]) + static_cast<double>(lo[0]), static_cast<double>(hi[1]) + static_cast<double>(lo[1]),
            static_cast<double>(hi[2]) + static_cast<double>(lo[2])};
}
}  // namespace

SampleGrid::SampleGrid(const ViewGeometry& geometry, const Volume& volume) {
    const VhView v = kernel_view(geometry, volume, 0);
    origin = pair_value(v.origin, v.origin_lo);
    axis_u = pair_value(v.axis_u, v.axis_u_lo);
    axis_v = pair_value(v.axis_v, v.axis_v_lo);
    step = pair_value(v.step, v.step_lo);
    for (int a = 0; a < 3; ++a) upper[a] = static_cast<double>(volume.dims[a]) - 0.5;
}

std::array<double, 3> SampleGrid::position(int a, int b, int k) const {
    std::array<double, 3> c{};
    const double da = a, db = b, dk = static_cast<double>(k) + 0.5;
    for (int i = 0; i < 3; ++i) {
        volatile double au = da * axis_u[i];  // volatile: keeps every product rounded, as FP_CONTRACT OFF does
        volatile double start_u = origin[i] + au;
        volatile double bv = db * axis_v[i];
        volatile double start = start_u + bv;
        volatile double ks = dk * step[i];
        c[i] = start + ks;
    }
    return c;
}

bool SampleGrid::inside(const std::array<double, 3>& c) const {
    for (int i = 0; i < 3; ++i)
        if (!(c[i] >= -0.5 && c[i] <= upper[i])) return false;
    return true;
}

std::array<std::int64_t, 3> nearest_voxel(const std::array<double, 3>& c, const std::array<std::int64_t, 3>& dims) {
    std::array<std::int64_t, 3> idx{};
    for (int a = 0; a < 3; ++a) {
        const double up = std::max(c[a] + 0.5, 0.0);
        idx[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::min(up, 9.0e18)), 0, dims[a] - 1);
    }
    return idx;
}

int ValueClassifier::cell(double value, int cells) const {
    if (!(span_f > 0.0f)) return 0;
    const float rel = static_cast<float>(value) - lo_f;
    const double q = std::clamp(static_cast<double>(rel) * static_cast<double>(cells) / static_cast<double>(span_f), 0.0,
                                static_cast<double>(cells - 1));
    return static_cast<int>(q);
}

}  // namespace vh

// Views and the per-view result of a visibility-histogram computation (docs/semantics.md); its settings.
#pragma once
#include <cstdint>
#include <vector>

#include "core/histogram_settings.hpp"

namespace vh {

struct View {
    double yaw = 0.0;    // degrees
    double pitch = 0.0;  // degrees
};

// The view sweep (docs/semantics.md, Geometry): V yaws i*360/V at one pitch.
std::vector<View> view_sweep(int views, double pitch);

struct ViewHistogram {
    View view;
    std::vector<double> visibility;      // M_b = S_b / C_b
    std::vector<double> visibility_sum;  // S_b
    std::vector<std::uint64_t> count;    // C_b
    double ray_opacity_sum = 0.0;        // sum over rays of 1 - T_final
    std::uint64_t terminated_rays = 0;   // rays stopped by early termination
    double ert_bound = 0.0;              // ert * terminated_rays: the most visibility termination dropped
};

// Fills visibility from visibility_sum and count.
void finish_means(ViewHistogram& histogram);

}  // namespace vh

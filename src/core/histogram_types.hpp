// Settings of a visibility-histogram computation and the per-view result (docs/semantics.md).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace vh {

enum class Interpolation { Trilinear, Nearest };
std::string to_string(Interpolation interpolation);
Interpolation parse_interpolation(const std::string& name);

struct HistogramSettings {
    int bins = 32;
    int tf_entries = 256;
    double step = 1.0;         // in units of min spacing
    double ray_spacing = 1.0;  // in units of min spacing
    double ert = 0.0;          // early-ray-termination threshold on T; 0 = off
    Interpolation interpolation = Interpolation::Trilinear;
    std::optional<std::pair<double, double>> range;  // value range [lo, hi]; default min/max of the volume
};

// Checks ranges of every field; throws UsageError naming the option.
void validate(const HistogramSettings& settings);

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

// Validation and small helpers for histogram settings and results.
#include "core/histogram_types.hpp"

#include <cmath>

#include "core/error.hpp"

namespace vh {

std::string to_string(Interpolation interpolation) {
    return interpolation == Interpolation::Nearest ? "nearest" : "trilinear";
}

Interpolation parse_interpolation(const std::string& name) {
    if (name == "trilinear") return Interpolation::Trilinear;
    if (name == "nearest") return Interpolation::Nearest;
    throw UsageError("--interpolation must be trilinear or nearest, not '" + name + "'");
}

void validate(const HistogramSettings& s) {
    if (s.bins < 1 || s.bins > 65536) throw UsageError("--bins must be in 1..65536, got " + std::to_string(s.bins));
    if (s.tf_entries < 1 || s.tf_entries > 65536)
        throw UsageError("--tf-entries must be in 1..65536, got " + std::to_string(s.tf_entries));
    if (!std::isfinite(s.step) || s.step <= 0.0) throw UsageError("--step must be a positive number");
    if (!std::isfinite(s.ray_spacing) || s.ray_spacing <= 0.0) throw UsageError("--ray-spacing must be a positive number");
    if (!std::isfinite(s.ert) || s.ert < 0.0 || s.ert > 1.0) throw UsageError("--ert must be in [0, 1]");
    if (s.range) {
        const auto [lo, hi] = *s.range;
        if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo)
            throw UsageError("--range LO HI needs finite LO <= HI");
    }
}

std::vector<View> view_sweep(int views, double pitch) {
    if (views < 1 || views > 100000) throw UsageError("--views must be in 1..100000, got " + std::to_string(views));
    std::vector<View> out;
    out.reserve(views);
    for (int i = 0; i < views; ++i) out.push_back({i * 360.0 / views, pitch});
    return out;
}

void finish_means(ViewHistogram& h) {
    h.visibility.assign(h.visibility_sum.size(), 0.0);
    for (std::size_t b = 0; b < h.visibility_sum.size(); ++b)
        h.visibility[b] = h.count[b] ? h.visibility_sum[b] / static_cast<double>(h.count[b]) : 0.0;
}

}  // namespace vh

// The view sweep and small helpers for histogram results.
#include "core/histogram_types.hpp"

#include "core/error.hpp"

namespace vh {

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

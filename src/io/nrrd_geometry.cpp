// NRRD geometry helpers (see nrrd_geometry.hpp).
#include "io/nrrd_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace vh::io_detail {

namespace {
std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}
}  // namespace

std::array<double, 3> nrrd_spacing_from_extent(const Source& src, const std::string& mins, const std::string& maxs,
                                               const std::optional<std::string>& centers,
                                               const std::vector<std::int64_t>& sizes,
                                               const std::array<std::size_t, 3>& axes) {
    const auto lo = split_ws(mins), hi = split_ws(maxs);
    const auto ce = centers ? split_ws(*centers) : std::vector<std::string>{};
    if (lo.size() != sizes.size()) src.fail("field 'axis mins' has " + std::to_string(lo.size()) + " values, expected " + std::to_string(sizes.size()));
    if (hi.size() != sizes.size()) src.fail("field 'axis maxs' has " + std::to_string(hi.size()) + " values, expected " + std::to_string(sizes.size()));
    if (centers && ce.size() != sizes.size()) src.fail("field 'centers' has " + std::to_string(ce.size()) + " values, expected " + std::to_string(sizes.size()));
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    for (int a = 0; a < 3; ++a) {
        const std::size_t k = axes[a];
        const auto mn = parse_double(lo[k]), mx = parse_double(hi[k]);
        if (!mn) src.fail("field 'axis mins' holds '" + lo[k] + "', not a number");
        if (!mx) src.fail("field 'axis maxs' holds '" + hi[k] + "', not a number");
        if (std::isnan(*mn) || std::isnan(*mx)) continue;  // unknown: spacing stays 1
        bool node = false;
        if (!ce.empty()) {
            const std::string c = lower(ce[k]);
            if (c == "node") node = true;
            else if (c != "cell" && c != "?\?\?" && c != "none" && c != "-")
                src.fail("field 'centers' holds '" + ce[k] + "' (expected cell, node or ???)");
        }
        if (node && sizes[k] < 2) continue;
        spacing[a] = std::fabs(*mx - *mn) / static_cast<double>(node ? sizes[k] - 1 : sizes[k]);
    }
    return spacing;
}

std::optional<std::string> nrrd_direction_warning(const std::vector<std::optional<std::vector<double>>>& vectors,
                                                  const std::array<std::size_t, 3>& axes,
                                                  const std::array<double, 3>& spacing) {
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) {
            const auto& va = vectors[axes[a]];
            const auto& vb = vectors[axes[b]];
            if (!va || !vb || va->size() != vb->size()) continue;
            double dot = 0;
            for (std::size_t i = 0; i < va->size(); ++i) dot += (*va)[i] * (*vb)[i];
            const double cosine = dot / (spacing[a] * spacing[b]);
            if (std::fabs(cosine) > 1e-4) {
                const double degrees = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / M_PI;
                return "space directions are not orthogonal (axes " + std::to_string(a) + " and " + std::to_string(b) +
                       " meet at " + num(degrees) + " degrees); the shear is dropped: each axis's spacing is its "
                       "direction's length (" + num(spacing[0]) + ", " + num(spacing[1]) + ", " + num(spacing[2]) + ")";
            }
        }
    return std::nullopt;
}

}  // namespace vh::io_detail

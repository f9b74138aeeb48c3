// The volume summary of `vishist info` (see volume_info.hpp).
#include "io/volume_info.hpp"

#include <algorithm>
#include <cmath>

namespace vh {

std::vector<std::int64_t> data_histogram(const Volume& v, double lo, double hi, int bins) {
    std::vector<std::int64_t> counts(static_cast<std::size_t>(bins), 0);
    const double width = hi > lo ? (hi - lo) / bins : 1.0;
    const std::int64_t n = v.voxel_count();
    for (std::int64_t i = 0; i < n; ++i) {
        const auto b = static_cast<std::int64_t>(std::floor((v.value_at(i) - lo) / width));
        ++counts[static_cast<std::size_t>(std::clamp<std::int64_t>(b, 0, bins - 1))];
    }
    return counts;
}

std::string volume_format_name(const Volume& v, bool raw) {
    return v.format.empty() ? (raw ? "raw" : "unknown") : v.format;
}

nlohmann::json volume_info_json(const Volume& v, const std::string& path, bool raw, int bins) {
    const auto [lo, hi] = v.min_max();
    nlohmann::json doc;
    doc["file"] = path;
    doc["format"] = volume_format_name(v, raw);
    doc["dims"] = v.dims;
    doc["spacing"] = v.spacing;
    doc["type"] = to_string(v.type);
    doc["range"] = {lo, hi};
    doc["details"] = v.details;
    doc["warnings"] = v.warnings;
    doc["histogram"] = {{"bins", bins}, {"lo", lo}, {"hi", hi}, {"counts", data_histogram(v, lo, hi, bins)}};
    return doc;
}

}  // namespace vh

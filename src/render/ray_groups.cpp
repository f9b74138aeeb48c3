// Regrouping of a run cache's rays into groups of about equal run count, walked in lockstep by single_tf_groups.
#include "render/ray_groups.hpp"

#include <algorithm>

namespace vh {

std::optional<RayGroups> group_rays(const std::vector<std::uint16_t>& ids, const std::vector<std::uint64_t>& offsets,
                                    std::uint16_t noop, int rays_per_group, int items) {
    const std::size_t k = static_cast<std::size_t>(std::max(1, rays_per_group));
    const std::size_t rays = offsets.empty() ? 0 : offsets.size() - 1;
    std::vector<std::uint32_t> order;
    for (std::size_t r = 0; r < rays; ++r)
        if (offsets[r + 1] > offsets[r]) order.push_back(static_cast<std::uint32_t>(r));
    const auto length = [&](std::uint32_t r) { return offsets[r + 1] - offsets[r]; };
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return length(a) > length(b); });

    RayGroups out;
    out.rays = order.size();
    std::uint64_t padded = 0;
    for (std::size_t g = 0; g < order.size(); g += k) padded += length(order[g]) * k;
    if (padded >= (std::uint64_t{1} << 32)) return std::nullopt;
    out.runs.reserve(padded);
    for (std::size_t g = 0; g < order.size(); g += k) {
        const std::uint64_t rows = length(order[g]);  // the group's longest ray (the order is by length)
        out.groups.push_back(static_cast<std::uint32_t>(out.runs.size()));
        out.groups.push_back(static_cast<std::uint32_t>(rows));
        for (std::uint64_t i = 0; i < rows; ++i)
            for (std::size_t lane = 0; lane < k; ++lane) {
                const bool has_ray = g + lane < order.size();
                const std::uint32_t r = has_ray ? order[g + lane] : 0;
                out.runs.push_back(has_ray && i < length(r) ? ids[offsets[r] + i] : noop);
            }
    }
    // Work-items over consecutive groups, each about runs / items runs.
    const std::size_t groups = out.groups.size() / 2, parts = static_cast<std::size_t>(std::max(1, items));
    out.item_first.assign(1, 0);
    std::uint64_t done = 0;
    for (std::size_t g = 0; g < groups; ++g) {
        done += std::uint64_t{out.groups[2 * g + 1]} * k;
        if (out.item_first.size() < parts && done * parts >= padded * out.item_first.size())
            out.item_first.push_back(static_cast<std::uint32_t>(g + 1));
    }
    while (out.item_first.size() < parts + 1) out.item_first.push_back(static_cast<std::uint32_t>(groups));
    return out;
}

}  // namespace vh

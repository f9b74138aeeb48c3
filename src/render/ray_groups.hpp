// The runs of a view's rays regrouped for the one-TF walk over ray groups (kernels/single_tf.cl, single_tf_groups).
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

namespace vh {

// The non-empty rays sorted by run count (longest first, ties in ray order), `rays_per_group` consecutive rays per
// group. A group's runs are stored row by row: runs[start + i * rays_per_group + k] is run i of the group's ray k,
// or `noop` past that ray's end (and for the rays the last group lacks), so a group is one sequential stream walked
// in lockstep with no branch per run. Sorting by run count keeps the padding small. The groups are split into
// `items` consecutive ranges of about equal runs (one work-item each).
struct RayGroups {
    std::vector<std::uint16_t> runs;
    std::vector<std::uint32_t> groups;      // per group: start (index into runs), length (rows): 2 words
    std::vector<std::uint32_t> item_first;  // items + 1 entries: work-item w walks groups [item_first[w], item_first[w + 1])
    std::uint64_t rays = 0;                 // non-empty rays grouped
};

// `ids`: the pair id of each run; `offsets`: rays + 1 run offsets (ray r's runs are ids[offsets[r] .. offsets[r + 1])).
// Returns nothing when the padded runs do not fit 32-bit starts.
std::optional<RayGroups> group_rays(const std::vector<std::uint16_t>& ids, const std::vector<std::uint64_t>& offsets,
                                    std::uint16_t noop, int rays_per_group, int items);

}  // namespace vh

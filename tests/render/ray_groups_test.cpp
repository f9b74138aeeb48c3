// The regrouping of a run cache's rays for single_tf_groups: every ray's runs appear once, in order, in one lane of
// one group, padded with the no-op id; groups sorted by length; the work-items cover the groups.
#include "render/ray_groups.hpp"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

namespace vh {
namespace {

constexpr std::uint16_t kNoop = 999;

// Rays with 0..max_runs runs of ids < kNoop.
void random_rays(unsigned seed, std::size_t rays, int max_runs, std::vector<std::uint16_t>& ids,
                 std::vector<std::uint64_t>& offsets) {
    std::mt19937 rng(seed);
    offsets.assign(1, 0);
    ids.clear();
    for (std::size_t r = 0; r < rays; ++r) {
        const int n = static_cast<int>(rng() % (max_runs + 1));
        for (int i = 0; i < n; ++i) ids.push_back(static_cast<std::uint16_t>(rng() % kNoop));
        offsets.push_back(ids.size());
    }
}

TEST(RayGroups, EveryRayAppearsOnceInOrderPaddedWithTheNoop) {
    for (const int k : {1, 3, 4}) {
        std::vector<std::uint16_t> ids;
        std::vector<std::uint64_t> offsets;
        random_rays(7 + k, 1001, 30, ids, offsets);
        const std::optional<RayGroups> g = group_rays(ids, offsets, kNoop, k, 16);
        ASSERT_TRUE(g.has_value());
        const std::size_t groups = g->groups.size() / 2;
        std::size_t nonempty = 0;
        for (std::size_t r = 0; r + 1 < offsets.size(); ++r) nonempty += offsets[r + 1] > offsets[r];
        EXPECT_EQ(g->rays, nonempty);
        EXPECT_EQ(groups, (nonempty + k - 1) / k);
        // Each lane of each group read back, its padding cut: the rays' run sequences, each once.
        std::vector<std::vector<std::uint16_t>> lanes, rays;
        std::uint32_t previous_rows = ~0u;
        std::size_t padding = 0;
        for (std::size_t gi = 0; gi < groups; ++gi) {
            const std::uint32_t start = g->groups[2 * gi], rows = g->groups[2 * gi + 1];
            EXPECT_LE(rows, previous_rows) << "groups sorted by length";
            previous_rows = rows;
            for (int lane = 0; lane < k; ++lane) {
                std::vector<std::uint16_t> seq;
                bool ended = false;
                for (std::uint32_t i = 0; i < rows; ++i) {
                    const std::uint16_t id = g->runs.at(start + i * k + lane);
                    if (id == kNoop) {
                        ended = true;
                        ++padding;
                    } else {
                        EXPECT_FALSE(ended) << "a no-op only past the ray's end";
                        seq.push_back(id);
                    }
                }
                if (!seq.empty()) lanes.push_back(seq);
            }
        }
        for (std::size_t r = 0; r + 1 < offsets.size(); ++r)
            if (offsets[r + 1] > offsets[r]) rays.emplace_back(ids.begin() + offsets[r], ids.begin() + offsets[r + 1]);
        EXPECT_EQ(g->runs.size(), ids.size() + padding);
        std::sort(lanes.begin(), lanes.end());
        std::sort(rays.begin(), rays.end());
        EXPECT_EQ(lanes, rays);
        // The work-items: consecutive ranges covering all groups.
        ASSERT_EQ(g->item_first.size(), 17u);
        EXPECT_EQ(g->item_first.front(), 0u);
        EXPECT_EQ(g->item_first.back(), groups);
        EXPECT_TRUE(std::is_sorted(g->item_first.begin(), g->item_first.end()));
    }
}

// Rays of equal length fill their groups without padding; no rays give no groups.
TEST(RayGroups, EqualRaysNeedNoPaddingAndNoRaysNoGroups) {
    std::vector<std::uint16_t> ids(8 * 5, 3);
    std::vector<std::uint64_t> offsets;
    for (std::uint64_t r = 0; r <= 8; ++r) offsets.push_back(r * 5);
    const auto g = group_rays(ids, offsets, kNoop, 4, 4);
    ASSERT_TRUE(g.has_value());
    EXPECT_EQ(g->runs.size(), ids.size());
    EXPECT_EQ(g->groups, (std::vector<std::uint32_t>{0, 5, 20, 5}));
    const auto none = group_rays({}, std::vector<std::uint64_t>(5, 0), kNoop, 4, 4);
    ASSERT_TRUE(none.has_value());
    EXPECT_TRUE(none->runs.empty());
    EXPECT_EQ(none->item_first, (std::vector<std::uint32_t>(5, 0)));
}

}  // namespace
}  // namespace vh

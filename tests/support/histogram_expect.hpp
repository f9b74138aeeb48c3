// GoogleTest checks shared by the tests that compare two marches' histograms bit for bit.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/histogram_types.hpp"

namespace vh::test {

// Every view's counts, sums, ray opacity and terminated rays are bitwise equal.
inline void expect_same_histograms(const std::vector<ViewHistogram>& expected, const std::vector<ViewHistogram>& actual,
                                   const std::string& what) {
    ASSERT_EQ(expected.size(), actual.size()) << what;
    for (std::size_t v = 0; v < expected.size(); ++v) {
        EXPECT_EQ(expected[v].count, actual[v].count) << what << ", view " << v;
        EXPECT_EQ(expected[v].visibility_sum, actual[v].visibility_sum) << what << ", view " << v;
        EXPECT_EQ(expected[v].ray_opacity_sum, actual[v].ray_opacity_sum) << what << ", view " << v;
        EXPECT_EQ(expected[v].terminated_rays, actual[v].terminated_rays) << what << ", view " << v;
    }
}

// Every view took at least one sample (a comparison of two empty histograms proves nothing).
inline void expect_every_view_sampled(const std::vector<ViewHistogram>& histograms, const std::string& what) {
    for (std::size_t v = 0; v < histograms.size(); ++v) {
        std::uint64_t samples = 0;
        for (std::uint64_t c : histograms[v].count) samples += c;
        EXPECT_GT(samples, 0u) << what << ", view " << v;
    }
}

}  // namespace vh::test

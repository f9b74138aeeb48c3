// The search RNG: mt19937_64's specified output and the explicit distributions built on it.
#include <gtest/gtest.h>

#include "search/random.hpp"

namespace vh {
namespace {

TEST(SearchRngTest, EngineIsTheStandardMt19937_64) {
    // The standard fixes the 10000th output of a default-seeded mt19937_64 (seed 5489).
    SearchRng rng(5489);
    std::uint64_t x = 0;
    for (int i = 0; i < 10000; ++i) x = rng.next();
    EXPECT_EQ(x, 9981545732273789042ull);
}

TEST(SearchRngTest, UniformIsTheTop53BitsAndIntegersStayInRange) {
    SearchRng a(42), b(42);
    for (int i = 0; i < 1000; ++i) {
        const std::uint64_t raw = a.next();
        const double u = b.uniform();
        EXPECT_EQ(u, static_cast<double>(raw >> 11) / 9007199254740992.0);
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
    }
    SearchRng c(7);
    std::vector<int> seen(5, 0);
    for (int i = 0; i < 5000; ++i) {
        const int v = c.between(3, 7);
        ASSERT_GE(v, 3);
        ASSERT_LE(v, 7);
        ++seen[static_cast<std::size_t>(v - 3)];
    }
    for (int s : seen) EXPECT_GT(s, 850);  // 1000 expected each; 850 is > 4.5 sigma below
    EXPECT_EQ(c.below(1), 0u);
}

}  // namespace
}  // namespace vh

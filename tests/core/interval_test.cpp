// Tests of core/interval: validation, which of n cells a closed interval meets (the last cell closed), and its mass.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "core/error.hpp"
#include "core/interval.hpp"

namespace vh {
namespace {

TEST(Interval, ValidateRefusesNonFiniteOutOfRangeAndReversedEnds) {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    EXPECT_NO_THROW(validate({0.0, 1.0}));
    EXPECT_NO_THROW(validate({0.4, 0.4}));
    EXPECT_THROW(validate({nan, 0.5}), UsageError);
    EXPECT_THROW(validate({0.2, inf}), UsageError);
    EXPECT_THROW(validate({-0.01, 0.5}), UsageError);
    EXPECT_THROW(validate({0.5, 1.01}), UsageError);
    EXPECT_THROW(validate({0.6, 0.5}), UsageError);
    try {
        validate({0.6, 0.5});
        FAIL() << "no throw";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("--interval"), std::string::npos) << e.what();
    }
}

TEST(Interval, CellsAreHalfOpenExceptTheLastWhichHoldsOne) {
    // Cell i of 8 is [i/8, (i+1)/8): a point on a boundary belongs to the cell above it.
    EXPECT_FALSE(cell_meets(1, 8, {0.25, 0.25}));
    EXPECT_TRUE(cell_meets(2, 8, {0.25, 0.25}));
    EXPECT_TRUE(cell_meets(7, 8, {1.0, 1.0}));   // x = 1 is clamped into the last cell
    EXPECT_FALSE(cell_meets(6, 8, {1.0, 1.0}));
    EXPECT_TRUE(cell_meets(0, 1, {0.0, 0.0}));  // one cell holds everything
    EXPECT_TRUE(cell_meets(0, 1, {1.0, 1.0}));
}

TEST(Interval, BinsOfTheWholeRangeAreAllBinsAndOfAPointExactlyOne) {
    for (int bins : {1, 2, 7, 32, 256}) {
        EXPECT_EQ(interval_bins(bins, {0.0, 1.0}).size(), static_cast<std::size_t>(bins));
        for (double x : {0.0, 0.123, 0.5, 0.999, 1.0}) {
            const std::vector<int> got = interval_bins(bins, {x, x});
            ASSERT_EQ(got.size(), 1u) << bins << " bins, x = " << x;
            const int want = x >= 1.0 ? bins - 1 : static_cast<int>(x * bins);
            EXPECT_EQ(got[0], want) << bins << " bins, x = " << x;
        }
    }
}

TEST(Interval, MassSumsTheBinsMet) {
    const std::vector<double> h{1.0, 2.0, 4.0, 8.0};
    EXPECT_EQ(interval_mass(h, {0.0, 1.0}), 15.0);
    EXPECT_EQ(interval_mass(h, {0.3, 0.6}), 2.0 + 4.0);  // bins 1 and 2
    EXPECT_EQ(interval_mass(h, {1.0, 1.0}), 8.0);
    EXPECT_EQ(interval_mass(h, {0.5, 0.5}), 4.0);
}

}  // namespace
}  // namespace vh

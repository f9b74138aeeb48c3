// Every number read from a file is checked for type, integrality and range: the helper itself, then one test per key
// of the histogram, goal, TF and TF-table files (the reproducers of issue 12 among them), each a one-line error
// naming the file, the key and the bound.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/checked_number.hpp"
#include "io/histogram_json.hpp"
#include "search/goal.hpp"
#include "tf/tf_table_file.hpp"
#include "support/test_support.hpp"
#include "tf/transfer_function.hpp"

namespace vh {
namespace {

using nlohmann::json;

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "<no error>";
}

TEST(CheckedInteger, AcceptsWholeNumbersInRange) {
    EXPECT_EQ(checked_integer<int>(32.0, "f", "k", 1, 65536), 32);
    EXPECT_EQ(checked_integer<int>(json(65536), "f", "k", 1, 65536), 65536);
    EXPECT_EQ(checked_integer<std::uint64_t>(json(std::numeric_limits<std::uint64_t>::max()), "f", "k", 0,
                                             std::numeric_limits<std::uint64_t>::max()),
              std::numeric_limits<std::uint64_t>::max());
    EXPECT_EQ(checked_integer<std::int64_t>(json(-5), "f", "k", -10, 10), -5);
    EXPECT_EQ(checked_integer<std::uint64_t>(json(1e15), "f", "k", 0, std::numeric_limits<std::uint64_t>::max()),
              1000000000000000u);
}

TEST(CheckedInteger, RejectsWhatACastWouldMangle) {
    const std::uint64_t u64max = std::numeric_limits<std::uint64_t>::max();
    EXPECT_EQ(error_of([] { checked_integer<int>(1e10, "h.json", "settings.bins", 1, 65536); }),
              "h.json: \"settings.bins\" is 10000000000, must be a whole number in [1, 65536]");
    EXPECT_EQ(error_of([] { checked_integer<int>(2.5, "h.json", "k", 1, 65536); }),
              "h.json: \"k\" is 2.5, must be a whole number in [1, 65536]");
    EXPECT_NE(error_of([&] { checked_integer<std::uint64_t>(1e300, "h.json", "count[0]", 0, u64max); }).find("1e+300"),
              std::string::npos);
    EXPECT_NE(error_of([&] { checked_integer<std::uint64_t>(18446744073709551616.0, "f", "k", 0, u64max); }),
              "<no error>");  // 2^64 does not fit
    EXPECT_NE(error_of([&] { checked_integer<std::uint64_t>(-1.0, "f", "k", 0, u64max); }), "<no error>");
    EXPECT_NE(error_of([] { checked_integer<std::int64_t>(9223372036854775808.0, "f", "k", 0, INT64_MAX); }),
              "<no error>");  // 2^63
    EXPECT_NE(error_of([] { checked_integer<int>(std::nan(""), "f", "k", 0, 1); }).find("NaN"), std::string::npos);
    EXPECT_NE(error_of([] { checked_integer<int>(json(-1), "f", "k", 0, 1); }), "<no error>");
    EXPECT_NE(error_of([] { checked_integer<int>(json(std::uint64_t{1} << 40), "f", "k", 0, 1 << 30); }), "<no error>");
    EXPECT_NE(error_of([] { checked_integer<int>(json("12"), "f", "k", 0, 100); }).find("string, not a number"),
              std::string::npos);
    EXPECT_NE(error_of([] { checked_integer<int>(json(true), "f", "k", 0, 100); }).find("not a number"), std::string::npos);
}

TEST(CheckedDouble, RejectsOutOfRangeAndNonNumbers) {
    EXPECT_DOUBLE_EQ(checked_double(json(0.5), "f", "ert", 0, 1), 0.5);
    EXPECT_EQ(error_of([] { checked_double(json(1.5), "t.json", "settings.ert", 0, 1); }),
              "t.json: \"settings.ert\" is 1.5, must be a number in [0, 1]");
    EXPECT_NE(error_of([] { checked_double(json(nullptr), "f", "k", 0, 1); }).find("null, not a number"), std::string::npos);
}

// --- one test per key ------------------------------------------------------------------------------------------

enum class Reader { Histogram, Goal, Tf, Table };

struct KeyCase {
    const char* key;     // test name
    Reader reader;
    std::string text;    // the file
    std::string expect;  // substring of the one-line error (the key and the bound)
};

const char* kView = R"("yaw": 0, "pitch": 0, "visibility": [0.5, 0.5], "visibility_sum": [1, 1], "count": [2, 2])";

std::string histogram(const std::string& settings, const std::string& view_extra = "", const std::string& volume = "") {
    return std::string(R"({"volume": {"path": "v", "dims": [2, 2, 2], "spacing": [1, 1, 1], "type": "uint8", "range": [0, 1])") +
           volume + R"(}, "settings": {"bins": 2, "tf_entries": 256)" + settings + R"(}, "views": [{)" + kView + view_extra +
           "}]}";
}

std::string goal(const std::string& extra, const std::string& goal_list = "[0.5, 0.5]") {
    return R"({"kind": "vishist-goal", "goal": )" + goal_list + R"(, "interval": [0.25, 0.5], "scale": 2)" + extra + "}";
}

std::vector<KeyCase> key_cases() {
    return {
        {"bins", Reader::Histogram, histogram(R"(, "bins": 1e10)"), "\"settings.bins\" is 10000000000, must be a whole number in [1, 65536]"},
        {"tf_entries", Reader::Histogram, histogram(R"(, "tf_entries": 1e10)"), "\"settings.tf_entries\" is 10000000000, must be a whole number in [1, 65536]"},
        {"image", Reader::Histogram, histogram(R"(, "image": [1e10, 4])"), "\"settings.image[0]\" is 10000000000, must be a whole number in [0, 16777216]"},
        {"image_height", Reader::Histogram, histogram(R"(, "image": [4, 2.5])"), "\"settings.image[1]\" is 2.5"},
        {"samples_per_ray", Reader::Histogram, histogram(R"(, "samples_per_ray": -1.5)"), "\"settings.samples_per_ray\" is -1.5, must be a whole number in [0, 2147483647]"},
        {"step", Reader::Histogram, histogram(R"(, "step": -1)"), "\"settings.step\" is -1, must be a positive number"},
        {"ray_spacing", Reader::Histogram, histogram(R"(, "ray_spacing": "x")"), "\"settings.ray_spacing\" is string, not a number"},
        {"ert", Reader::Histogram, histogram(R"(, "ert": 2)"), "\"settings.ert\" is 2, must be a number in [0, 1]"},
        {"dims", Reader::Histogram, histogram("", "", R"(, "dims": [1e30, 2, 2])"), "\"volume.dims[0]\" is 1e+30, must be a whole number in [1, 2147483648]"},
        {"dims_zero", Reader::Histogram, histogram("", "", R"(, "dims": [2, 0, 2])"), "\"volume.dims[1]\" is 0, must be a whole number in [1, 2147483648]"},
        {"spacing", Reader::Histogram, histogram("", "", R"(, "spacing": [1, -1, 1])"), "\"volume.spacing[1]\" is -1, must be a positive number"},
        {"range", Reader::Histogram, histogram("", "", R"(, "range": [0, "a"])"), "\"volume.range[1]\" is string, not a number"},
        {"count_huge", Reader::Histogram, histogram("", R"(, "count": [1e300, 3])"), "\"views[0].count[0]\" is 1.0000000000000001e+300, must be a whole number in [0, 18446744073709551615]"},
        {"count_fraction", Reader::Histogram, histogram("", R"(, "count": [1.5, 3])"), "\"views[0].count[0]\" is 1.5"},
        {"count_negative", Reader::Histogram, histogram("", R"(, "count": [-1, 3])"), "\"views[0].count[0]\" is -1"},
        {"terminated_rays_negative", Reader::Histogram, histogram("", R"(, "terminated_rays": -1.5)"), "\"views[0].terminated_rays\" is -1.5, must be a whole number in [0, 18446744073709551615]"},
        {"terminated_rays_huge", Reader::Histogram, histogram("", R"(, "terminated_rays": 1e20)"), "\"views[0].terminated_rays\" is 1e+20"},
        {"yaw", Reader::Histogram, histogram("", R"(, "yaw": "north")"), "\"views[0].yaw\" is string, not a number"},
        {"pitch", Reader::Histogram, histogram("", R"(, "pitch": null)"), "\"views[0].pitch\" is null, not a number"},
        {"ray_opacity_sum", Reader::Histogram, histogram("", R"(, "ray_opacity_sum": -3)"), "\"views[0].ray_opacity_sum\" is -3"},
        {"ert_bound", Reader::Histogram, histogram("", R"(, "ert_bound": -3)"), "\"views[0].ert_bound\" is -3"},
        {"visibility", Reader::Histogram, R"({"views": [{"visibility": [1, -2]}]})", "\"views[0].visibility\"[1] is negative"},
        {"goal_values", Reader::Goal, goal("", "[0.5, 1e400]"), "not valid JSON"},
        {"goal_negative", Reader::Goal, goal("", "[0.5, -1]"), "\"goal[1]\" is -1, must be a number >= 0"},
        {"interval", Reader::Goal, R"({"kind": "vishist-goal", "goal": [1], "interval": [1e300, 2], "scale": 2})", "\"interval[0]\" is 1.0000000000000001e+300, must be a number in [0, 1]"},
        {"scale", Reader::Goal, R"({"kind": "vishist-goal", "goal": [1], "interval": [0, 1], "scale": "x"})", "\"scale\" is string, not a number"},
        {"add", Reader::Goal, R"({"kind": "vishist-goal", "goal": [1], "interval": [0, 1], "add": [1]})", "\"add\" is array, not a number"},
        {"goal_view", Reader::Goal, goal(R"(, "view": {"yaw": "x"})"), "\"view.yaw\" is string, not a number"},
        {"tf_point_x", Reader::Tf, R"({"opacity": [[0, 0], ["a", 1]]})", "\"opacity point 1 x\" is string, not a number"},
        {"tf_point_alpha", Reader::Tf, R"({"opacity": [[0, 0], [1, 1.5]]})", "opacity point 1 has alpha 1.500000 outside [0, 1]"},
        {"tf_color", Reader::Tf, R"({"opacity": [[0, 0], [1, 1]], "color": [[0, 1, 1, null]]})", "\"color point 0\" is null, not a number"},
        {"table_entries", Reader::Table, R"({"table": {"entries": 1e10, "rows": 1, "alpha": [[0.5]]}})", "\"table.entries\" is 10000000000, must be a whole number in [1, 65536]"},
        {"table_rows", Reader::Table, R"({"table": {"entries": 1, "rows": -1.5, "alpha": [[0.5]]}})", "\"table.rows\" is -1.5, must be a whole number in [1, 16777216]"},
        {"table_alpha", Reader::Table, R"({"table": {"entries": 2, "rows": 1, "alpha": [[0.5, 7]]}})", "\"table.alpha[0][1]\" is 7, must be a number in [0, 1]"},
    };
}

class NumberKey : public ::testing::TestWithParam<KeyCase> {};

TEST_P(NumberKey, IsRejectedWithOneLineNamingFileKeyAndBound) {
    const KeyCase& c = GetParam();
    const auto dir = test::temp_dir("keys");
    const std::string path = (dir / (std::string(c.key) + ".json")).string();
    test::write_file(path, c.text);
    const std::string error = error_of([&] {
        switch (c.reader) {
            case Reader::Histogram: read_histogram_json(path); break;
            case Reader::Goal: read_goal_file(path); break;
            case Reader::Tf: read_transfer_function(path); break;
            case Reader::Table: read_tf_table_file(path, 1, 0, 1); break;
        }
    });
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
    EXPECT_NE(error.find(c.expect), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

INSTANTIATE_TEST_SUITE_P(Files, NumberKey, ::testing::ValuesIn(key_cases()),
                         [](const auto& info) { return std::string(info.param.key); });

}  // namespace
}  // namespace vh

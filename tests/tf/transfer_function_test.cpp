// Transfer functions: our JSON and ParaView presets, sampling at entry centres, and rejection of bad files.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "support/test_support.hpp"
#include "tf/transfer_function.hpp"

namespace vh {
namespace {

std::string write_tf(const std::string& name, const std::string& text) {
    const auto path = test::temp_dir("tf") / name;
    test::write_file(path, text);
    return path.string();
}

void expect_rejected(const std::string& text, const std::string& key_word) {
    const std::string path = write_tf("bad.json", text);
    try {
        read_transfer_function(path);
        FAIL() << "accepted: " << text;
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(path, 0), 0u) << message;
        EXPECT_NE(message.find(key_word), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
}

TEST(TransferFunction, SamplesControlPointsAtEntryCentres) {
    const std::string path = write_tf("tf.json", R"({"opacity": [[0, 0], [0.5, 1], [1, 0]], "color": [[0, 1, 0, 0], [1, 0, 0, 1]]})");
    const TransferFunction tf = read_transfer_function(path);
    const TfTable table = sample_table(tf, 4, 0, 255);
    ASSERT_EQ(table.alpha.size(), 4u);
    // centres 1/8, 3/8, 5/8, 7/8 on the tent 0 -> 1 -> 0
    EXPECT_DOUBLE_EQ(table.alpha[0], 0.25);
    EXPECT_DOUBLE_EQ(table.alpha[1], 0.75);
    EXPECT_DOUBLE_EQ(table.alpha[2], 0.75);
    EXPECT_DOUBLE_EQ(table.alpha[3], 0.25);
    const auto rgb = sample_color(tf, 0.25, 0, 255);
    EXPECT_DOUBLE_EQ(rgb[0], 0.75);
    EXPECT_DOUBLE_EQ(rgb[2], 0.25);
}

TEST(TransferFunction, DataSpaceIsNormalisedOverTheValueRange) {
    const std::string path = write_tf("tf.json", R"({"space": "data", "opacity": [[100, 0], [300, 1]]})");
    const TfTable table = sample_table(read_transfer_function(path), 2, 100, 300);
    EXPECT_DOUBLE_EQ(table.alpha[0], 0.25);
    EXPECT_DOUBLE_EQ(table.alpha[1], 0.75);
    // outside the control points the end values extend
    const TfTable wide = sample_table(read_transfer_function(path), 4, 0, 400);
    EXPECT_DOUBLE_EQ(wide.alpha[0], 0.0);
    EXPECT_DOUBLE_EQ(wide.alpha[3], 1.0);
}

TEST(TransferFunction, ReadsParaViewPresetsRescaledToTheData) {
    const std::string path = write_tf(
        "preset.json",
        R"([{"Name": "x", "ColorSpace": "RGB", "RGBPoints": [-1, 0, 0, 0, 1, 1, 1, 1], "Points": [-1, 0, 0.5, 0, 1, 0.8, 0.5, 0]}])");
    const TransferFunction tf = read_transfer_function(path);
    ASSERT_EQ(tf.opacity.size(), 2u);
    EXPECT_DOUBLE_EQ(tf.opacity[0].x, 0.0);
    EXPECT_DOUBLE_EQ(tf.opacity[1].x, 1.0);
    EXPECT_DOUBLE_EQ(sample_table(tf, 2, 0, 1).alpha[1], 0.6);
    EXPECT_EQ(tf.color.size(), 2u);
}

TEST(TransferFunction, RampIsTheDefault) {
    const TfTable table = sample_table(ramp_transfer_function(), 256, 0, 1);
    for (int i = 0; i < 256; ++i) EXPECT_DOUBLE_EQ(table.alpha[i], (i + 0.5) / 256);
}

TEST(TransferFunction, RejectsBadFiles) {
    expect_rejected(R"({"opacity": [[0, 0], [0.5, NaN]]})", "not valid JSON");  // JSON has no NaN literal
    expect_rejected(R"({"opacity": [[0, 0], [0.5, 1.5]]})", "outside [0, 1]");
    expect_rejected(R"({"opacity": [[0, 0], [0.5, -0.1]]})", "outside [0, 1]");
    expect_rejected(R"({"opacity": [[0.5, 0], [0.2, 1]]})", "sorted");
    expect_rejected(R"({"opacity": [[0, 0], [1e999, 1]]})", "");  // parses to inf: rejected one way or another
    expect_rejected(R"({"opacity": []})", "non-empty");
    expect_rejected(R"({"opacity": [[0, 0, 1]]})", "not [x, alpha]");
    expect_rejected(R"({"opacity": [[0, "a"]]})", "not a number");
    expect_rejected(R"({"opacity": [[0, 0]], "space": "log"})", "space");
    expect_rejected(R"({"opacity": [[0, 0]], "color": [[0, 2, 0, 0]]})", "colour");
    expect_rejected(R"({"colour": 1})", "neither");
    expect_rejected(R"([{"Points": [0, 0.5, 0.5]}])", "quadruples");
    expect_rejected("{\"opacity\": [[0, 0], [1, 1]", "not valid JSON");
    EXPECT_THROW(read_transfer_function("/nonexistent/tf.json"), InputError);
}

TEST(TransferFunction, TablesWithNaNAreRejected) {
    TfTable table;
    table.entries = 2;
    table.alpha = {0.5, std::nan("")};
    EXPECT_THROW(validate(table, "tf"), UsageError);
    table.alpha = {0.5, 1.0000001};
    EXPECT_THROW(validate(table, "tf"), UsageError);
    table.alpha = {0.5};
    EXPECT_THROW(validate(table, "tf"), UsageError);
}

TEST(TransferFunction, WriteReadRoundTrip) {
    TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {0.3, 0.25}, {1.0, 1.0}};
    tf.color = {{0.0, {0.1, 0.2, 0.3}}, {1.0, {1.0, 0.5, 0.0}}};
    const auto path = (test::temp_dir("tf-rt") / "tf.json").string();
    write_transfer_function(tf, path);
    const TransferFunction back = read_transfer_function(path);
    ASSERT_EQ(back.opacity.size(), 3u);
    EXPECT_DOUBLE_EQ(back.opacity[1].alpha, 0.25);
    EXPECT_DOUBLE_EQ(back.color[0].rgb[2], 0.3);
}

}  // namespace
}  // namespace vh

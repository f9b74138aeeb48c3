// TF files written by the field's own tools, copied from their repositories (tests/data/README.md gives commit and
// licence): ImageVis3D's DemoData/c60.1dt and Inviwo's matlab/turbo-like.itf. Each is read and checked against the
// file itself: the values stated here were read off the file, and every entry is compared with an independent parse.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/test_support.hpp"
#include "tf/tf_import.hpp"
#include "tf/transfer_function.hpp"

namespace vh {
namespace {

std::string data(const std::string& name) { return (test::project_dir() / "tests" / "data" / "tf" / name).string(); }

TEST(RealTfFiles, ImageVis3DC60) {
    const std::string path = data("imagevis3d_c60.1dt");
    const ImportedTf t = import_transfer_function(path);
    EXPECT_EQ(t.format, "ImageVis3D 1D transfer function (.1dt)");
    ASSERT_EQ(t.tf.opacity.size(), 256u);
    ASSERT_EQ(t.tf.color.size(), 256u);
    // Lines of the file (entry i on line i + 2; CRLF line ends as in the repository): r g b a.
    EXPECT_EQ(t.tf.color[48].rgb[1], 0.01875);        // "0 0.01875 0 0"
    EXPECT_EQ(t.tf.opacity[48].alpha, 0.0);
    EXPECT_EQ(t.tf.color[87].rgb[1], 0.822917);       // "0 0.822917 0 0.025"
    EXPECT_EQ(t.tf.opacity[87].alpha, 0.025);
    EXPECT_EQ(t.tf.opacity[180].alpha, 0.046875);     // "0 0 0 0.046875"
    EXPECT_EQ(t.tf.color[255].rgb[0], 0.978125);      // "0.978125 0 0 1"
    EXPECT_EQ(t.tf.opacity[255].alpha, 1.0);
    EXPECT_EQ(t.tf.opacity[255].x, 1.0);
    EXPECT_DOUBLE_EQ(t.tf.opacity[85].x, 85.0 / 255.0);  // entry v at value v of 8-bit data

    // Every entry against a plain parse of the file.
    std::ifstream in(path, std::ios::binary);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    ASSERT_EQ(v.size(), 1u + 4u * 256u);
    EXPECT_EQ(v[0], 256.0);
    for (int i = 0; i < 256; ++i) {
        EXPECT_EQ(t.tf.color[i].rgb[0], v[1 + 4 * i]) << i;
        EXPECT_EQ(t.tf.color[i].rgb[1], v[2 + 4 * i]) << i;
        EXPECT_EQ(t.tf.color[i].rgb[2], v[3 + 4 * i]) << i;
        EXPECT_EQ(t.tf.opacity[i].alpha, v[4 + 4 * i]) << i;
    }
    // Sampled at 256 entries (x = (i + 1/2)/256 between the file's i/255 positions): within the file's alpha range.
    const TfTable table = sample_table(t.tf, 256, 0.0, 1.0);
    EXPECT_EQ(table.alpha[0], 0.0);
    EXPECT_EQ(table.alpha[255], 1.0);
}

TEST(RealTfFiles, InviwoTurboLike) {
    const ImportedTf t = import_transfer_function(data("inviwo_turbo-like.itf"));
    EXPECT_EQ(t.format, "Inviwo transfer function (.itf)");
    EXPECT_FALSE(t.tf.data_space);  // <type content="0" />: relative positions
    EXPECT_TRUE(t.warnings.empty());
    ASSERT_EQ(t.tf.opacity.size(), 17u);
    ASSERT_EQ(t.tf.color.size(), 17u);
    for (const auto& p : t.tf.opacity) EXPECT_EQ(p.alpha, 1.0);  // every w="1"
    EXPECT_EQ(t.tf.opacity.front().x, 0.0);
    EXPECT_EQ(t.tf.opacity.back().x, 1.0);
    // <pos content="0.48484848484848486" /> <rgba x="0.6" y="0.99607843" z="0.25882354" w="1" />
    EXPECT_EQ(t.tf.color[9].x, 0.48484848484848486);
    EXPECT_EQ(t.tf.color[9].rgb[0], 0.6);
    EXPECT_EQ(t.tf.color[9].rgb[1], 0.99607843);
    EXPECT_EQ(t.tf.color[9].rgb[2], 0.25882354);
    // <pos content="0.9300699300699301" /> <rgba x="0.69803923" y="0.101960786" z="0.003921569" w="1" />
    EXPECT_EQ(t.tf.color[15].x, 0.9300699300699301);
    EXPECT_EQ(t.tf.color[15].rgb[2], 0.003921569);
    const auto rgb = sample_color(t.tf, 0.0, 0.0, 1.0);
    EXPECT_EQ(rgb[0], 0.1882353);
}

}  // namespace
}  // namespace vh

// TF import from the field's tools and export back (tests/data/tf: real files from ParaView, Slicer, VolView and
// Voreen with their provenance in tests/data/README.md, and files written by each format's documentation). Values
// asserted are those the files state (their control points) or closed forms of ParaView's midpoint/sharpness curve.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "support/test_support.hpp"
#include "tf/tf_export.hpp"
#include "tf/tf_import.hpp"

namespace vh {
namespace {

std::string data(const std::string& name) { return (test::project_dir() / "tests" / "data" / "tf" / name).string(); }

bool has_warning(const ImportedTf& t, const std::string& word) {
    for (const auto& w : t.warnings)
        if (w.find(word) != std::string::npos) return true;
    return false;
}

void expect_refused(const std::string& spec, const std::string& keyword) {
    try {
        (void)import_transfer_function(spec);
        ADD_FAILURE() << "expected an error for " << spec;
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(keyword), std::string::npos) << msg;
        EXPECT_EQ(msg.find("json.exception"), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

TEST(TfImport, ParaViewColourOnlyPresetsGetARampAndAWarning) {
    const ImportedTf t = import_transfer_function(data("paraview_colormaps_excerpt.json"));
    EXPECT_EQ(t.format, "ParaView preset 'Cool to Warm'");
    ASSERT_EQ(t.tf.opacity.size(), 2u);
    EXPECT_EQ(t.tf.opacity[1].alpha, 1.0);
    EXPECT_TRUE(has_warning(t, "colours only"));
    EXPECT_TRUE(has_warning(t, "3 presets"));
    ASSERT_EQ(t.tf.color.size(), 3u);
    EXPECT_DOUBLE_EQ(t.tf.color[1].rgb[0], 0.865);  // "Cool to Warm" RGBPoints: 0.5 -> 0.865 0.865 0.865
    const ImportedTf xray = import_transfer_function(data("paraview_colormaps_excerpt.json") + "#X Ray");
    EXPECT_EQ(xray.format, "ParaView preset 'X Ray'");
    EXPECT_DOUBLE_EQ(xray.tf.color[0].rgb[0], 1.0);
    EXPECT_DOUBLE_EQ(xray.tf.color[1].rgb[0], 0.0);
    expect_refused(data("paraview_colormaps_excerpt.json") + "#Viridis",
                   "no preset named 'Viridis' (3 presets: 'Cool to Warm', 'Black-Body Radiation', 'X Ray')");
}

TEST(TfImport, ParaViewMidpointAndSharpnessAreSampledAsVtkDoes) {
    // Points: (0, 0, mid 0.25, sharp 0) (1, 1, mid 0.5, sharp 1) (2, 0.2, 0.5, 0.5) (4, 0.6); trailing commas.
    const ImportedTf t = import_transfer_function(data("paraview_midpoint_sharpness.json"));
    const TfTable table = sample_table(t.tf, 400, 0, 1);  // x normalised over [0, 4]
    const auto at = [&](double x_data) {
        const int e = static_cast<int>(x_data / 4.0 * 400);  // entry centre (e + 0.5)/400 * 4
        return std::make_pair((e + 0.5) / 400.0 * 4.0, table.alpha[e]);
    };
    // segment 0..1, midpoint 0.25, linear: alpha reaches 0.5 at x = 0.25, and 0.75 at x = 0.625
    auto [x, a] = at(0.1);
    EXPECT_NEAR(a, 0.5 * x / 0.25, 2e-3);
    std::tie(x, a) = at(0.6);
    EXPECT_NEAR(a, 0.5 + 0.5 * (x - 0.25) / 0.75, 2e-3);
    // segment 1..2, sharpness 1: a step from 1 to 0.2 at the midpoint x = 1.5
    EXPECT_DOUBLE_EQ(at(1.4).second, 1.0);
    EXPECT_DOUBLE_EQ(at(1.6).second, 0.2);
    // segment 2..4, sharpness 0.5: VTK's Hermite curve, checked against vtk_segment_value at entry centres
    std::tie(x, a) = at(2.7);
    EXPECT_NEAR(a, tf_detail::vtk_segment_value(0.2, 0.6, 0.5, 0.5, (x - 2.0) / 2.0), 2e-3);
    EXPECT_DOUBLE_EQ(tf_detail::vtk_segment_value(0.2, 0.6, 0.5, 0.5, 0.5), 0.4);  // symmetric: the middle value
}

TEST(TfImport, VolViewOpacityPointsAndAbsoluteRange) {
    const ImportedTf bone = import_transfer_function(data("volview_medical_excerpt.json") + "#CT-Bone");
    EXPECT_FALSE(bone.tf.data_space);  // rescaled to the data range, like ParaView
    ASSERT_EQ(bone.tf.opacity.size(), 4u);
    EXPECT_DOUBLE_EQ(bone.tf.opacity[2].x, (641.385 + 3024) / (3071.0 + 3024));
    EXPECT_DOUBLE_EQ(bone.tf.opacity[2].alpha, 0.715686);
    const ImportedTf abs = import_transfer_function(data("volview_absolute_range.json"));  // trailing commas too
    EXPECT_TRUE(abs.tf.data_space);
    EXPECT_DOUBLE_EQ(abs.tf.opacity[2].x, 600);
    EXPECT_DOUBLE_EQ(abs.tf.opacity[2].alpha, 0.8);
}

TEST(TfImport, SlicerPresetsVpAndVpJson) {
    const ImportedTf fat = import_transfer_function(data("slicer_presets_excerpt.xml") + "#CT-Fat");
    EXPECT_EQ(fat.format, "Slicer presets.xml preset 'CT-Fat'");
    EXPECT_TRUE(fat.tf.data_space);
    ASSERT_EQ(fat.tf.opacity.size(), 7u);
    EXPECT_DOUBLE_EQ(fat.tf.opacity[2].x, -99);
    EXPECT_DOUBLE_EQ(fat.tf.opacity[2].alpha, 0.15);
    EXPECT_FALSE(has_warning(fat, "gradient opacity"));  // 6 0 1 985.12 1 988 1: constant 1, nothing is ignored
    const ImportedTf first = import_transfer_function(data("slicer_presets_excerpt.xml"));
    EXPECT_EQ(first.format, "Slicer presets.xml preset 'CT-AAA'");
    EXPECT_TRUE(has_warning(first, "4 presets"));
    expect_refused(data("slicer_presets_excerpt.xml") + "#CT-Nothing", "no VolumeProperty named 'CT-Nothing'");

    const ImportedTf vp = import_transfer_function(data("ct_bone.vp"));
    EXPECT_EQ(vp.format, "Slicer volume property (.vp)");
    ASSERT_EQ(vp.tf.opacity.size(), 4u);
    EXPECT_DOUBLE_EQ(vp.tf.opacity[2].x, 641.385);
    ASSERT_EQ(vp.tf.color.size(), 4u);
    EXPECT_DOUBLE_EQ(vp.tf.color[1].rgb[1], 0.254902);
    EXPECT_FALSE(has_warning(vp, "gradient"));  // 4 0 1 255 1 is constant 1

    const ImportedTf js = import_transfer_function(data("gradient.vp.json"));
    EXPECT_TRUE(js.tf.data_space);
    EXPECT_DOUBLE_EQ(sample_table(js.tf, 10, 0, 1000).alpha[4], 0.8 * (450.0 - 200.0) / 400.0);
    EXPECT_TRUE(has_warning(js, "gradient opacity is ignored"));
    EXPECT_TRUE(has_warning(js, "scalarOpacityUnitDistance 2.0"));
}

TEST(TfImport, InviwoVoreenImageVis3D) {
    const ImportedTf itf = import_transfer_function(data("small.itf"));
    ASSERT_EQ(itf.tf.opacity.size(), 3u);
    EXPECT_DOUBLE_EQ(itf.tf.opacity[1].x, 0.25);
    EXPECT_DOUBLE_EQ(itf.tf.opacity[1].alpha, 0.5);
    EXPECT_DOUBLE_EQ(itf.tf.color[2].rgb[0], 1.0);

    const ImportedTf split = import_transfer_function(data("split_keys.tfi"));
    const TfTable t = sample_table(split.tf, 1000, 0, 1);
    EXPECT_NEAR(t.alpha[499], 0.2 * 499.5 / 500, 1e-12);         // left of the split key: up to 51/255
    EXPECT_NEAR(t.alpha[500], 0.8 + 0.2 * (500.5 - 500) / 500, 1e-12);  // right of it: from 204/255
    // Voreen's own flowreen_ct_heart.tfi: thresholds lower 0 / upper 0.15259 cut the opacity to 0 above 0.15259
    const ImportedTf heart = import_transfer_function(data("flowreen_ct_heart.tfi"));
    const TfTable h = sample_table(heart.tf, 100, 0, 1);
    EXPECT_DOUBLE_EQ(h.alpha[5], 1.0);
    EXPECT_DOUBLE_EQ(h.alpha[50], 0.0);
    EXPECT_TRUE(has_warning(heart, "thresholds"));

    const ImportedTf dt = import_transfer_function(data("ramp5.1dt"));
    ASSERT_EQ(dt.tf.opacity.size(), 5u);
    EXPECT_DOUBLE_EQ(dt.tf.opacity[2].x, 0.5);
    EXPECT_DOUBLE_EQ(dt.tf.opacity[2].alpha, 0.4);
    EXPECT_DOUBLE_EQ(dt.tf.color[3].rgb[0], 1.0);
}

TEST(TfImport, RefusedFilesGiveClearErrors) {
    expect_refused(data("value_gradient.2dt"), "2D transfer functions (value x gradient magnitude) are not supported");
    const auto dir = test::temp_dir("tf-bad");
    const auto put = [&](const std::string& name, const std::string& text) {
        test::write_file(dir / name, text);
        return (dir / name).string();
    };
    expect_refused(put("a.json", R"({"Name": "x", "ColorSpace": "RGB"})"), "neither");
    expect_refused(put("b.json", R"([{"Name": "x", "Points": [0, 0, 0.5]}])"), "quadruples");
    expect_refused(put("c.json", "[{\"Name\": \"x\", \"Points\": [0, 0, 0.5, 0, 1,]"), "not valid JSON");
    expect_refused(put("d.xml", "<Something/>"), "root element <Something> is not a known TF format");
    expect_refused(put("e.tfi", "<VoreenData><TransFuncIntensity><Keys/></TransFuncIntensity></VoreenData>"), "no keys");
    expect_refused(put("f.tfi", "<VoreenData><TransFuncGradient/></VoreenData>"), "only 1D intensity TFs");
    expect_refused(put("g.1dt", "3\n0 0 0 0\n1 1 1 1\n"), "expected 12");
    expect_refused(put("h.vp", "1\n1\n0.1\n0.9\n0.2\n10\n3 0 0 1\n4 0 1 255 1\n4 0 1 1 1\n"), "line 7 (scalar opacity)");
    expect_refused(put("i.itf", "<InviwoTreeData><dataPoints><point><pos x=\"0\"/></point></dataPoints></InviwoTreeData>"),
                   "lacks <pos> or <rgba>");
    expect_refused(put("j.json", R"({"opacity": [[0, 0], [1, 2]]})"), "outside [0, 1]");
    expect_refused(put("k.itf", "<InviwoTreeData"), "not well-formed XML");
    expect_refused(put("l.txt", ""), "is empty");
    expect_refused(put("m.json", R"({"opacity": [[0, 0], [1, 1]]})") + "#name", "names no preset");
    expect_refused((dir / "missing.json").string(), "cannot open");
    // Negative counts (found by scripts/fuzz.sh under UBSan: they were cast to size_t before the check).
    expect_refused(put("n.1dt", "\n -4"), "the first number must be the entry count (2 to 1073741824), not -4");
    expect_refused(put("o.1dt", "1e300 0 0 0 0"), "the first number must be the entry count");
    expect_refused(put("p.vp", "1\n1\n0.1\n0.9\n0.2\n1.2\n -302486 3\n0.2\n1071 0.70\n0"),
                   "line 7 (scalar opacity) must be a count N followed by N values in groups of 2");
    expect_refused(put("r.xml", "<MRML><VolumeProperty name=\"x\" scalarOpacity=\"-4 0 0\" colorTransfer=\"4 0 1 1 1\"/></MRML>"),
                   "scalarOpacity must be a count N followed by N values in groups of 2");
    expect_refused(put("q.vp", "1\n1\n0.1\n0.9\n0.2\n10\n1e300 0 0\n2 0 1\n4 0 1 1 1\n"), "line 7 (scalar opacity)");
}

// The format table decides in order: a refused suffix, the content, the suffix, a guess from the text.
TEST(TfImportTable, SuffixContentAndGuessPickTheRow) {
    const auto dir = test::temp_dir("tf-table");
    const auto copy_as = [&](const std::string& from, const std::string& name) {
        std::filesystem::copy_file(data(from), dir / name, std::filesystem::copy_options::overwrite_existing);
        return (dir / name).string();
    };
    const auto put = [&](const std::string& name, const std::string& text) {
        test::write_file(dir / name, text);
        return (dir / name).string();
    };
    EXPECT_EQ(import_transfer_function(copy_as("ct_bone.vp", "bone.txt")).format, "Slicer volume property (.vp)");
    EXPECT_EQ(import_transfer_function(copy_as("ramp5.1dt", "ramp.txt")).format, "ImageVis3D 1D transfer function (.1dt)");
    EXPECT_EQ(import_transfer_function(put("json.1dt", R"({"opacity": [[0, 0], [1, 1]]})")).format, "vishist TF");
    expect_refused(put("json.2dt", R"({"opacity": [[0, 0], [1, 1]]})"), "2D transfer functions");
    expect_refused(put("one_line.txt", "0 0 0 0"), "unknown transfer function format (supported: " +
                                                       supported_tf_formats() + ")");
    for (const TfImportFormat& f : tf_import_formats()) {
        EXPECT_TRUE(f.read) << f.name;
        EXPECT_EQ(supported_tf_formats().find(f.name) == std::string::npos, f.refused) << f.name;
        EXPECT_TRUE(f.told_by_content || f.guessed_from || !f.suffixes.empty()) << f.name << " is never chosen";
    }
}

// ours -> theirs -> ours: the sampled table is unchanged (Voreen stores 0..255 integers: within half a step).
TEST(TfExport, RoundTripsThroughEveryFormat) {
    TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {0.2, 0.0}, {0.5, 0.6}, {0.5, 0.2}, {0.9, 1.0}};  // a step at 0.5
    tf.color = {{0.0, {0.0, 0.0, 1.0}}, {1.0, {1.0, 0.5, 0.0}}};
    tf.source = "test";
    const TfTable want = sample_table(tf, 256, 0, 1);
    const auto dir = test::temp_dir("tf-export");
    for (const auto& f : tf_export_formats()) {
        SCOPED_TRACE(f.name);
        const std::optional<std::pair<double, double>> range =
            f.data_space ? std::optional<std::pair<double, double>>({-100.0, 300.0}) : std::nullopt;
        const auto path = dir / (std::string("tf.") + f.name);
        test::write_file(path, export_transfer_function(tf, f.name, range, "round trip"));
        const ImportedTf back = import_transfer_function(path.string());
        EXPECT_EQ(back.tf.data_space, f.data_space);
        const TfTable got = f.data_space ? sample_table(back.tf, 256, -100, 300) : sample_table(back.tf, 256, 0, 1);
        const double tolerance = std::string(f.name) == "tfi" ? 0.5 / 255 + 1e-12 : 1e-12;
        for (int i = 0; i < 256; ++i) ASSERT_NEAR(got.alpha[i], want.alpha[i], tolerance) << i;
    }
    EXPECT_THROW(export_transfer_function(tf, "slicer", std::nullopt, "x"), UsageError);  // needs --range
    EXPECT_THROW(export_transfer_function(tf, "nope", std::nullopt, "x"), UsageError);
}

}  // namespace
}  // namespace vh

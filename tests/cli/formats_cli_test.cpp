// `vishist info` and `vishist tf convert` end to end: values of the test files, JSON keys, warnings on stderr, and
// clear one-line errors for refused inputs (no OpenCL device needed).
#include <algorithm>
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace vh {
namespace {

using Result = test::CliRun;
Result run(const std::string& args, const std::filesystem::path& dir) { return test::run_vishist(args, dir); }

TEST(InfoCli, DicomSeriesAsJson) {
    const auto dir = test::temp_dir("info-cli");
    const Result r = run("info tests/data/dicom/ct --json --bins 4", dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["format"], "DICOM series");
    EXPECT_EQ(doc["dims"], nlohmann::json::parse("[8, 6, 4]"));
    EXPECT_EQ(doc["spacing"], nlohmann::json::parse("[0.5, 0.7, 2.5]"));
    EXPECT_EQ(doc["type"], "int16");
    EXPECT_EQ(doc["range"], nlohmann::json::parse("[-1024, -667]"));
    // 192 voxels; value v = i + 10j + 100k - 1024 over 4 bins of width 89.25: k decides the bin for most
    std::int64_t total = 0;
    for (const auto& c : doc["histogram"]["counts"]) total += c.get<std::int64_t>();
    EXPECT_EQ(total, 192);
}

TEST(InfoCli, TextAndErrors) {
    const auto dir = test::temp_dir("info-cli-text");
    Result r = run("info tests/data/vtk/legacy_binary.vtk", dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("dims:    4 x 3 x 2 (24 voxels)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("spacing: 0.5 0.25 2"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("range:   0 .. 123"), std::string::npos) << r.out;
    r = run("info tests/data/dicom/two_series", dir);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("vishist: error: tests/data/dicom/two_series: DICOM: the folder holds 2 series"), std::string::npos)
        << r.err;
    r = run("info tests/data/dicom/two_series --series 1.2.3.4.6", dir);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("dims:    8 x 6 x 2"), std::string::npos) << r.out;
    r = run("info tests/data/make_test_data.py", dir);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("unknown volume format"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(TfConvertCli, ColourOnlyPresetWarnsAndConverts) {
    const auto dir = test::temp_dir("tf-cli");
    const auto out = dir / "cool.vp";
    Result r = run("tf convert 'tests/data/tf/paraview_colormaps_excerpt.json#X Ray' " + out.string() +
                       " --to slicer --range -1000 1000",
                   dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("vishist: warning: tests/data/tf/paraview_colormaps_excerpt.json#X Ray: the preset has colours "
                         "only"),
              std::string::npos)
        << r.err;
    // the ramp over -1000..1000 as Slicer scalar opacity: two points
    EXPECT_NE(test::read_file(out).find("\n4 -1000 0 1000 1\n"), std::string::npos) << test::read_file(out);
    r = run("tf convert " + out.string() + " - --to vishist", dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["space"], "data");
    EXPECT_EQ(doc["opacity"], nlohmann::json::parse("[[-1000, 0], [1000, 1]]"));
    r = run("tf convert tests/data/tf/small.itf " + (dir / "x.vp").string() + " --to slicer", dir);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("needs --range LO HI"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.vp"));
    r = run("tf convert tests/data/tf/value_gradient.2dt " + (dir / "y.json").string() + " --to vishist", dir);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("2D transfer functions"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vh

// Volumes written by the field's real tools (tests/data/make_tool_volumes.sh: nibabel 5.0.0 and teem's unu 1.12;
// tests/data/make_vtk_volumes.py: VTK 9.1), read by vishist and checked against what each tool reports about its
// own file: nibabel's shape, zooms and get_fdata() values and VTK's readers' dimensions, spacing and scalars
// (tests/data/tools/*.ref.txt), and unu's `unu head` and `unu save -f text` output
// (*.head.txt, *.values.txt). Neither tool is needed at test time: the files and the reports are committed.
#include <fstream>
#include <map>
#include <sstream>

#include "io/io_test_helpers.hpp"
#include "io/read_options.hpp"

namespace vh::test::io {
namespace {

fs::path tool_file(const std::string& name) { return project_dir() / "tests" / "data" / "tools" / name; }

// "key v1 v2 ..." lines of a nibabel report.
std::map<std::string, std::vector<std::string>> read_report(const fs::path& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    std::map<std::string, std::vector<std::string>> out;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream words(line);
        std::string key;
        words >> key;
        for (std::string w; words >> w;) out[key].push_back(w);
    }
    return out;
}

std::vector<double> numbers(const std::vector<std::string>& words) {
    std::vector<double> v;
    for (const auto& w : words) v.push_back(std::stod(w));
    return v;
}

void expect_matches_report(const std::string& file, const std::string& report, std::int64_t volume_index = 0) {
    SCOPED_TRACE(file);
    auto ref = read_report(tool_file(report));
    ReadOptions options;
    options.volume_index = volume_index;
    const Volume v = read_volume(tool_file(file).string(), std::nullopt, options);
    const std::vector<double> shape = numbers(ref["shape"]), zooms = numbers(ref["zooms"]);
    const std::vector<double> values = numbers(ref[volume_index == 0 ? "values" : "values_volume1"]);
    ASSERT_GE(shape.size(), 3u);
    for (int a = 0; a < 3; ++a) {
        EXPECT_EQ(v.dims[a], static_cast<std::int64_t>(shape[a])) << "axis " << a;
        // nibabel's zooms: pixdim as stored (float32 in NIfTI-1/Analyze, float64 in NIfTI-2), printed exactly.
        EXPECT_EQ(v.spacing[a], zooms[a]) << "axis " << a;
    }
    ASSERT_EQ(values.size(), static_cast<std::size_t>(v.voxel_count()));
    for (std::int64_t i = 0; i < v.voxel_count(); ++i) ASSERT_EQ(v.value_at(i), values[i]) << "voxel " << i;
}

TEST(ToolVolumes, NibabelNifti2Int32) { expect_matches_report("nifti2_int32.nii", "nifti2_int32.ref.txt"); }
TEST(ToolVolumes, NibabelNifti2Float64) { expect_matches_report("nifti2_float64.nii", "nifti2_float64.ref.txt"); }
TEST(ToolVolumes, NibabelNifti1Int8) { expect_matches_report("nifti1_int8.nii", "nifti1_int8.ref.txt"); }
TEST(ToolVolumes, NibabelNifti1UInt32) { expect_matches_report("nifti1_uint32.nii", "nifti1_uint32.ref.txt"); }
TEST(ToolVolumes, NibabelNifti1ScaledInt16) {
    // nibabel reports slope 0.5, intercept 10; get_fdata applies them, and so must we.
    const auto ref = read_report(tool_file("nifti1_int16_scaled.ref.txt"));
    ASSERT_EQ(ref.at("slope_inter"), (std::vector<std::string>{"0.5", "10.0"}));
    expect_matches_report("nifti1_int16_scaled.nii", "nifti1_int16_scaled.ref.txt");
}
TEST(ToolVolumes, NibabelNifti1FourDVolumes) {
    expect_matches_report("nifti1_4d_float32.nii", "nifti1_4d_float32.ref.txt", 0);
    expect_matches_report("nifti1_4d_float32.nii", "nifti1_4d_float32.ref.txt", 1);
}
TEST(ToolVolumes, NibabelNifti1PairFromEitherFile) {
    expect_matches_report("nifti1_pair_uint8.hdr", "nifti1_pair_uint8.ref.txt");
    expect_matches_report("nifti1_pair_uint8.img", "nifti1_pair_uint8.ref.txt");
}
TEST(ToolVolumes, NibabelAnalyze75) { expect_matches_report("analyze_int16.hdr", "analyze_int16.ref.txt"); }

// The "key: value" fields of `unu head` output.
std::map<std::string, std::string> read_head(const fs::path& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    std::map<std::string, std::string> out;
    for (std::string line; std::getline(in, line);) {
        const auto colon = line.find(": ");
        if (line.empty() || line[0] == '#' || colon == std::string::npos) continue;
        out[line.substr(0, colon)] = line.substr(colon + 2);
    }
    return out;
}

std::vector<double> read_values(const fs::path& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    return v;
}

void expect_matches_unu(const std::string& stem, const std::array<double, 3>& spacing) {
    SCOPED_TRACE(stem);
    const auto head = read_head(tool_file(stem + ".head.txt"));
    const std::vector<double> values = read_values(tool_file(stem + ".values.txt"));
    const Volume v = read_volume(tool_file(stem + ".nrrd").string());
    std::istringstream sizes(head.at("sizes"));
    for (int a = 0; a < 3; ++a) {
        std::int64_t n = 0;
        sizes >> n;
        EXPECT_EQ(v.dims[a], n) << "axis " << a;
        EXPECT_DOUBLE_EQ(v.spacing[a], spacing[a]) << "axis " << a;
    }
    if (head.count("spacings")) {  // stated by unu: must be what we read
        std::istringstream s(head.at("spacings"));
        for (int a = 0; a < 3; ++a) {
            double sp = 0;
            s >> sp;
            EXPECT_EQ(v.spacing[a], sp) << "axis " << a;
        }
    }
    ASSERT_EQ(values.size(), static_cast<std::size_t>(v.voxel_count()));
    for (std::int64_t i = 0; i < v.voxel_count(); ++i) ASSERT_EQ(v.value_at(i), values[i]) << "voxel " << i;
}

TEST(ToolVolumes, UnuEncodingsAndTypes) {
    for (const char* stem : {"nrrd_int_bzip2", "nrrd_int_ascii", "nrrd_int_hex", "nrrd_double_raw"}) {
        EXPECT_EQ(lower_text(read_head(tool_file(std::string(stem) + ".head.txt")).at("encoding")),
                  std::string(stem).substr(std::string(stem).rfind('_') + 1));
        expect_matches_unu(stem, {0.5, 1.5, 3.0});
    }
}

TEST(ToolVolumes, UnuAxisMinsMaxsWithCenters) {
    // unu head: axis mins 0 0 1, axis maxs 16 12.800000000000001 4, centerings cell cell node. teem's rule
    // (nrrdSpacingCalculate): cell (max - min)/N, node (max - min)/(N - 1) -> 3.2, 3.2, 1.5.
    const auto head = read_head(tool_file("nrrd_int_minmax.head.txt"));
    EXPECT_EQ(head.at("centerings"), "cell cell node");
    EXPECT_EQ(head.count("spacings"), 0u);
    expect_matches_unu("nrrd_int_minmax", {16.0 / 5.0, 12.800000000000001 / 4.0, 3.0 / 2.0});
}

// Written by VTK's own writers (vtkXMLImageDataWriter in every data mode, vtkStructuredPointsWriter binary and
// ascii) and read back by VTK's readers for the report; the reports' zooms are VTK's doubles, printed exactly.
TEST(ToolVolumes, VtkXmlAscii) { expect_matches_report("vtk_ascii_int16.vti", "vtk_ascii_int16.ref.txt"); }
TEST(ToolVolumes, VtkXmlInlineBase64) {
    expect_matches_report("vtk_base64_float32.vti", "vtk_base64_float32.ref.txt");
}
TEST(ToolVolumes, VtkXmlInlineBase64Zlib) {
    expect_matches_report("vtk_base64_zlib_int16.vti", "vtk_base64_zlib_int16.ref.txt");
}
TEST(ToolVolumes, VtkXmlAppendedRaw) {
    expect_matches_report("vtk_appended_raw_uint8.vti", "vtk_appended_raw_uint8.ref.txt");
}
TEST(ToolVolumes, VtkXmlAppendedZlib) {
    expect_matches_report("vtk_appended_zlib_float32.vti", "vtk_appended_zlib_float32.ref.txt");
}
TEST(ToolVolumes, VtkLegacyBinary) {
    expect_matches_report("vtk_legacy_binary_int16.vtk", "vtk_legacy_binary_int16.ref.txt");
}
TEST(ToolVolumes, VtkLegacyAscii) {
    expect_matches_report("vtk_legacy_ascii_float32.vtk", "vtk_legacy_ascii_float32.ref.txt");
}

}  // namespace
}  // namespace vh::test::io

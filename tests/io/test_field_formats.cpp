// The formats of the field's tools: DICOM series (GDCM), VTK .vti and legacy .vtk, NIfTI-2, Analyze/NIfTI pairs,
// wider NIfTI/NRRD types, 4D NIfTI, NRRD bzip2/ascii/hex and axis mins/maxs. Files in tests/data were written by
// tests/data/make_test_data.py (pydicom, gdcmconv, or by the VTK format documentation); their voxel (i, j, k) holds
// the stored value i + 10 j + 100 k. Other files are written here byte by byte following each format's header layout.
#include <bzlib.h>

#include <cmath>
#include <cstring>

#include "io/io_test_helpers.hpp"
#include "io/read_options.hpp"

namespace vh::test::io {
namespace {

fs::path data(const std::string& rel) { return project_dir() / "tests" / "data" / rel; }

double stored_value(std::int64_t i, std::int64_t j, std::int64_t k) { return static_cast<double>(i + 10 * j + 100 * k); }

bool has_warning(const Volume& v, const std::string& word) {
    for (const auto& w : v.warnings)
        if (lower_text(w).find(lower_text(word)) != std::string::npos) return true;
    return false;
}

// --- DICOM ---------------------------------------------------------------------------------------------------

// ct/: 8 x 6 pixels, 4 slices at z = 10, 12.5, 15, 17.5 written to files in the order 2, 0, 3, 1; Pixel Spacing
// 0.7 (rows) \ 0.5 (columns); Rescale (1, -1024). GDCM's gdcminfo reports Spacing (0.5, 0.7) for these files.
void expect_ct_series(const Volume& v) {
    EXPECT_EQ(v.dims, (std::array<std::int64_t, 3>{8, 6, 4}));
    EXPECT_DOUBLE_EQ(v.spacing[0], 0.5);
    EXPECT_DOUBLE_EQ(v.spacing[1], 0.7);
    EXPECT_DOUBLE_EQ(v.spacing[2], 2.5);
    EXPECT_EQ(v.type, VoxelType::Int16);  // stored int16 + intercept -1024 stays exact in int16
    for (std::int64_t k = 0; k < 4; ++k)
        for (std::int64_t j = 0; j < 6; ++j)
            for (std::int64_t i = 0; i < 8; ++i) ASSERT_EQ(v.value(i, j, k), stored_value(i, j, k) - 1024) << i << j << k;
    EXPECT_EQ(v.format, "DICOM series");
}

TEST(DicomSeries, FolderIsSortedByPositionWithRescaleApplied) { expect_ct_series(read_volume(data("dicom/ct").string())); }

TEST(DicomSeries, OneFileReadsItsWholeSeries) { expect_ct_series(read_volume(data("dicom/ct/im003.dcm").string())); }

TEST(DicomSeries, JpegLosslessDecodesToTheSameVoxels) {
    const Volume v = read_volume(data("dicom/ct_jpeg").string());
    expect_ct_series(v);
    bool mentions_jpeg = false;
    for (const auto& d : v.details) mentions_jpeg |= d.find("1.2.840.10008.1.2.4.70") != std::string::npos;
    EXPECT_TRUE(mentions_jpeg);
}

TEST(DicomSeries, FractionalSlopeGivesFloat32) {
    // uint16 stored, slope 0.5, slices 1.5 apart
    const Volume v = read_volume(data("dicom/mr_slope").string());
    EXPECT_EQ(v.type, VoxelType::Float32);
    EXPECT_DOUBLE_EQ(v.spacing[2], 1.5);
    EXPECT_DOUBLE_EQ(v.value(3, 2, 1), 0.5 * stored_value(3, 2, 1));
    EXPECT_DOUBLE_EQ(v.value(7, 5, 2), 0.5 * stored_value(7, 5, 2));
}

TEST(DicomSeries, SeveralSeriesNeedAChoice) {
    const std::string dir = data("dicom/two_series").string();
    expect_input_error([&] { (void)read_volume(dir); }, dir, "--series");
    expect_input_error([&] { (void)read_volume(dir); }, dir, "1.2.3.4.5 (3 files, CT, 'first')");
    expect_input_error([&] { (void)read_volume(dir); }, dir, "1.2.3.4.6 (2 files, CT, 'second')");
    ReadOptions o;
    o.series_uid = "1.2.3.4.6";
    const Volume b = read_volume(dir, std::nullopt, o);
    EXPECT_EQ(b.dims[2], 2);
    EXPECT_DOUBLE_EQ(b.spacing[2], 2.0);
    o.series_uid = "1.2.3.4.5";
    EXPECT_EQ(read_volume(dir, std::nullopt, o).dims[2], 3);
    o.series_uid = "9.9";
    expect_input_error([&] { (void)read_volume(dir, std::nullopt, o); }, dir, "no series with UID 9.9");
}

TEST(DicomSeries, UnevenGapsAndGantryTiltAreRefused) {
    const std::string uneven = data("dicom/uneven").string(), tilt = data("dicom/tilt").string();
    expect_input_error([&] { (void)read_volume(uneven); }, uneven, "uneven slice gaps (1 to 2 mm");
    expect_input_error([&] { (void)read_volume(tilt); }, tilt, "gantry tilt");
    expect_input_error([&] { (void)read_volume(tilt); }, tilt, "14.0362 degrees");  // atan(0.5 / 2)
}

TEST(DicomSeries, FolderWithoutDicomAndNonDicomFile) {
    const auto dir = temp_dir("dicom-empty");
    write_file(dir / "readme.txt", "no images here");
    expect_input_error([&] { (void)read_volume(dir.string()); }, dir.string(), "no DICOM image files");
    write_file(dir / "x.dcm", std::string(200, 'x'));
    expect_input_error([&] { (void)read_volume((dir / "x.dcm").string()); }, (dir / "x.dcm").string(), "DICOM");
}

// --- VTK -------------------------------------------------------------------------------------------------------

void expect_vtk_volume(const Volume& v) {
    EXPECT_EQ(v.dims, (std::array<std::int64_t, 3>{4, 3, 2}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 0.25, 2.0}));
    EXPECT_EQ(v.type, VoxelType::Int16);
    for (std::int64_t k = 0; k < 2; ++k)
        for (std::int64_t j = 0; j < 3; ++j)
            for (std::int64_t i = 0; i < 4; ++i) ASSERT_EQ(v.value(i, j, k), stored_value(i, j, k));
}

TEST(VtkImageData, EveryEncodingReadsTheSameVoxels) {
    for (const char* name : {"ascii.vti", "base64.vti", "base64_zlib.vti", "appended_raw.vti", "appended_zlib_be.vti",
                             "legacy_binary.vtk", "legacy_ascii.vtk"}) {
        SCOPED_TRACE(name);
        expect_vtk_volume(read_volume(data(std::string("vtk/") + name).string()));
    }
}

TEST(VtkImageData, SeveralArraysNeedAName) {
    const std::string path = data("vtk/two_arrays.vti").string();
    expect_input_error([&] { (void)read_volume(path); }, path, "several arrays ('density', 'other'); choose one with --array");
    ReadOptions o;
    o.array_name = "density";
    expect_vtk_volume(read_volume(path, std::nullopt, o));
    o.array_name = "other";
    const Volume other = read_volume(path, std::nullopt, o);
    EXPECT_EQ(other.type, VoxelType::Float32);
    EXPECT_EQ(other.min_max(), std::make_pair(0.5, 0.5));
    o.array_name = "nothing";
    expect_input_error([&] { (void)read_volume(path, std::nullopt, o); }, path, "no array named 'nothing'");
}

TEST(VtkImageData, RefusedFilesSayWhy) {
    const auto dir = temp_dir("vti-bad");
    const auto poly = dir / "p.vti";
    write_file(poly, "<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"><PolyData/></VTKFile>");
    expect_read_error(poly, "only ImageData");
    const auto broken = dir / "b.vti";
    write_file(broken, "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 1 0 1\">");
    expect_read_error(broken, "not well-formed XML");
    const auto lz4 = dir / "c.vti";
    write_file(lz4, "<VTKFile type=\"ImageData\" compressor=\"vtkLZ4DataCompressor\"><ImageData/></VTKFile>");
    expect_read_error(lz4, "vtkLZ4DataCompressor");
    const auto vec = dir / "v.vti";
    write_file(vec, "<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 0 0 0 0 0\"><Piece><PointData>"
                    "<DataArray type=\"Float32\" Name=\"v\" NumberOfComponents=\"3\" format=\"ascii\">1 2 3"
                    "</DataArray></PointData></Piece></ImageData></VTKFile>");
    expect_read_error(vec, "3 components");
    const auto poly_legacy = dir / "p.vtk";
    write_file(poly_legacy, "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 0 float\n");
    expect_read_error(poly_legacy, "only STRUCTURED_POINTS");
    const auto short_legacy = dir / "s.vtk";
    write_file(short_legacy, "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
                             "POINT_DATA 8\nSCALARS s short\nLOOKUP_TABLE default\n1234");
    expect_read_error(short_legacy, "truncated");
}

// --- NIfTI ---------------------------------------------------------------------------------------------------------

// A NIfTI-2 header (540 bytes, nifti2.h layout) + 4 extension bytes + payload.
std::string nifti2_file(const std::array<std::int64_t, 8>& dim, std::int16_t datatype, const std::array<double, 3>& pixdim,
                        const std::string& payload, double slope = 0, double inter = 0) {
    std::string h(544, '\0');
    put<std::int32_t>(h, 0, 540, false);
    std::memcpy(h.data() + 4, "n+2\0\r\n\032\n", 8);
    put<std::int16_t>(h, 12, datatype, false);
    for (int i = 0; i < 8; ++i) put<std::int64_t>(h, 16 + 8 * i, dim[i], false);
    put<double>(h, 104, 1.0, false);
    for (int i = 0; i < 3; ++i) put<double>(h, 112 + 8 * i, pixdim[i], false);
    put<std::int64_t>(h, 168, 544, false);
    put<double>(h, 176, slope, false);
    put<double>(h, 184, inter, false);
    return h + payload;
}

template <typename T>
std::string le_bytes(const std::vector<T>& v) {
    return with_order(as_bytes(v), sizeof(T), false);
}

TEST(Nifti, Nifti2Float64IsHeldAsFloat32) {
    const auto dir = temp_dir("nifti2");
    std::vector<double> values;
    for (int i = 0; i < 24; ++i) values.push_back(i * 0.25 - 1.0);
    write_file(dir / "d.nii", nifti2_file({3, 4, 3, 2, 1, 1, 1, 1}, 64, {0.5, 1.5, 3.0}, le_bytes(values)));
    const Volume v = read_volume((dir / "d.nii").string());
    EXPECT_EQ(v.format, "NIfTI-2");
    EXPECT_EQ(v.dims, (std::array<std::int64_t, 3>{4, 3, 2}));
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 1.5, 3.0}));
    EXPECT_EQ(v.type, VoxelType::Float32);
    for (int i = 0; i < 24; ++i) EXPECT_DOUBLE_EQ(v.value_at(i), i * 0.25 - 1.0);
    // float64 beyond float32's range is refused
    values[5] = 1e300;
    write_file(dir / "big.nii", nifti2_file({3, 4, 3, 2, 1, 1, 1, 1}, 64, {1, 1, 1}, le_bytes(values)));
    expect_read_error(dir / "big.nii", "beyond the float32 range");
}

TEST(Nifti, IntegerTypesAreHeldInTheNarrowestExactType) {
    const auto dir = temp_dir("nifti-types");
    const Synthetic s = make_synthetic(VoxelType::UInt8, {2, 2, 2});
    auto o = nifti_options_for(s);
    // int8 -> int16
    o.datatype = 256;
    std::vector<std::int8_t> i8{-128, -1, 0, 1, 2, 3, 100, 127};
    write_file(dir / "i8.nii", nifti_file(o, as_bytes(i8)));
    Volume v = read_volume((dir / "i8.nii").string());
    EXPECT_EQ(v.type, VoxelType::Int16);
    EXPECT_EQ(v.min_max(), std::make_pair(-128.0, 127.0));
    // int32 within uint16 -> uint16; beyond -> float32 (values exact below 2^24)
    o.datatype = 8;
    std::vector<std::int32_t> i32{0, 1, 2, 3, 4, 5, 6, 40000};
    write_file(dir / "i32.nii", nifti_file(o, as_bytes(i32)));
    v = read_volume((dir / "i32.nii").string());
    EXPECT_EQ(v.type, VoxelType::UInt16);
    EXPECT_DOUBLE_EQ(v.value_at(7), 40000);
    i32[0] = -5000000;
    write_file(dir / "i32b.nii", nifti_file(o, as_bytes(i32)));
    v = read_volume((dir / "i32b.nii").string());
    EXPECT_EQ(v.type, VoxelType::Float32);
    EXPECT_DOUBLE_EQ(v.value_at(0), -5000000);
    EXPECT_TRUE(v.warnings.empty());
    // uint32 above 2^24 -> float32 with a rounding warning
    o.datatype = 768;
    std::vector<std::uint32_t> u32{0, 1, 2, 3, 4, 5, 6, 4000000001u};
    write_file(dir / "u32.nii", nifti_file(o, as_bytes(u32)));
    v = read_volume((dir / "u32.nii").string());
    EXPECT_EQ(v.type, VoxelType::Float32);
    EXPECT_TRUE(has_warning(v, "2^24"));
}

TEST(Nifti, FourDimensionalPicksOneVolume) {
    const auto dir = temp_dir("nifti-4d");
    const Synthetic s = make_synthetic(VoxelType::UInt8, {2, 2, 2});
    auto o = nifti_options_for(s);
    o.dim = {4, 2, 2, 2, 3, 1, 1, 1};
    std::string payload;
    for (int t = 0; t < 3; ++t) payload += std::string(8, static_cast<char>(10 * (t + 1)));
    write_file(dir / "t.nii", nifti_file(o, payload));
    const std::string path = (dir / "t.nii").string();
    Volume v = read_volume(path);
    EXPECT_EQ(v.min_max(), std::make_pair(10.0, 10.0));
    EXPECT_TRUE(has_warning(v, "holds 3 volumes; read volume 0"));
    ReadOptions ro;
    ro.volume_index = 2;
    v = read_volume(path, std::nullopt, ro);
    EXPECT_EQ(v.min_max(), std::make_pair(30.0, 30.0));
    ro.volume_index = 3;
    expect_input_error([&] { (void)read_volume(path, std::nullopt, ro); }, path, "out of range: the file holds 3 volumes");
    o.dim = {5, 2, 2, 2, 1, 2, 1, 1};
    write_file(dir / "t5.nii", nifti_file(o, payload));
    expect_read_error(dir / "t5.nii", "only 3D volumes and 4D");
}

TEST(Nifti, AnalyzeAndNiftiPairsReadFromEitherFile) {
    const auto dir = temp_dir("nifti-pair");
    const Synthetic s = make_synthetic(VoxelType::Int16, {3, 2, 2});
    for (const char* magic : {"ni1", ""}) {  // NIfTI-1 pair, Analyze 7.5 (no magic)
        SCOPED_TRACE(magic);
        auto o = nifti_options_for(s);
        o.magic = magic;
        o.vox_offset = 0;
        const std::string header = nifti_file(o, "").substr(0, 348);
        write_file(dir / "p.hdr", header);
        write_file(dir / "p.img", s.bytes(false));
        for (const char* name : {"p.hdr", "p.img"}) {
            const Volume v = read_volume((dir / name).string());
            EXPECT_EQ(v.format, std::string(*magic ? "NIfTI-1" : "Analyze 7.5") + " (.hdr/.img pair)");
            EXPECT_EQ(v.spacing, s.spacing);
            for (std::int64_t i = 0; i < s.count(); ++i) ASSERT_DOUBLE_EQ(v.value_at(i), s.expected_value(i));
        }
    }
    fs::remove(dir / "p.img");
    expect_read_error(dir / "p.hdr", "no such file");
}

TEST(Nifti, SformDisagreeingWithPixdimWarns) {
    const auto dir = temp_dir("nifti-sform");
    const Synthetic s = make_synthetic(VoxelType::UInt8, {2, 2, 2});
    std::string f = nifti_file(nifti_options_for(s), s.bytes(false));  // pixdim 0.5 1.25 2
    put<std::int16_t>(f, 254, 1, false);                                // sform_code 1
    const float srow[12] = {0.5f, 0, 0, 0, 0, 1.25f, 0, 0, 0, 0, 3.0f, 0};
    for (int i = 0; i < 12; ++i) put<float>(f, 280 + 4 * i, srow[i], false);
    write_file(dir / "s.nii", f);
    Volume v = read_volume((dir / "s.nii").string());
    EXPECT_EQ(v.spacing, (std::array<double, 3>{0.5, 1.25, 2.0}));
    EXPECT_TRUE(has_warning(v, "sform's voxel sizes (0.5, 1.25, 3) disagree with pixdim (0.5, 1.25, 2); using pixdim"));
    put<float>(f, 280 + 40, 2.0f, false);  // now agreeing
    write_file(dir / "s.nii", f);
    v = read_volume((dir / "s.nii").string());
    EXPECT_TRUE(v.warnings.empty());
}

// --- NRRD ----------------------------------------------------------------------------------------------------------

std::string bzip2_bytes(const std::string& in) {
    std::string out(in.size() + in.size() / 100 + 600, '\0');
    unsigned len = static_cast<unsigned>(out.size());
    EXPECT_EQ(BZ2_bzBuffToBuffCompress(out.data(), &len, const_cast<char*>(in.data()), static_cast<unsigned>(in.size()),
                                       9, 0, 0),
              BZ_OK);
    out.resize(len);
    return out;
}

class NrrdEncodings : public ::testing::Test {
protected:
    fs::path dir = temp_dir("nrrd-enc");
    Synthetic s = make_synthetic(VoxelType::Int16, {5, 4, 3});
    fs::path nrrd(const std::string& extra, const std::string& payload, const std::string& name = "v.nrrd") {
        write_file(dir / name, nrrd_header(s, true) + extra + "\n" + payload);
        return dir / name;
    }
    void expect_synthetic(const fs::path& p) {
        const Volume v = read_volume(p.string());
        EXPECT_EQ(v.type, VoxelType::Int16);
        for (std::int64_t i = 0; i < s.count(); ++i) ASSERT_DOUBLE_EQ(v.value_at(i), s.expected_value(i)) << i;
    }
};

TEST_F(NrrdEncodings, Bzip2AsciiAndHex) {
    expect_synthetic(nrrd("encoding: bzip2\n", bzip2_bytes(s.bytes(true))));
    std::string ascii;
    for (std::int64_t i = 0; i < s.count(); ++i) ascii += std::to_string(static_cast<int>(s.expected_value(i))) + (i % 7 == 6 ? "\n" : " ");
    expect_synthetic(nrrd("encoding: ascii\n", ascii));
    std::string hex;
    static const char* digits = "0123456789abcdef";
    const std::string be = s.bytes(true);
    for (std::size_t i = 0; i < be.size(); ++i) {
        hex += digits[static_cast<unsigned char>(be[i]) >> 4];
        hex += digits[static_cast<unsigned char>(be[i]) & 15];
        if (i % 16 == 15) hex += '\n';
    }
    expect_synthetic(nrrd("encoding: hex\n", hex));
}

TEST_F(NrrdEncodings, BadEncodedDataIsRefused) {
    const std::string bz = bzip2_bytes(s.bytes(true));
    expect_read_error(nrrd("encoding: bzip2\n", bz.substr(0, bz.size() / 2)), "truncated");
    expect_read_error(nrrd("encoding: bzip2\n", "BZh9garbage-garbage-garbage"), "bzip2");
    expect_read_error(nrrd("encoding: bzip2\n", bzip2_bytes(s.bytes(true) + "xx")), "longer than expected");
    expect_read_error(nrrd("encoding: ascii\n", "1 2 3"), "holds 3 values, header says 60");
    expect_read_error(nrrd("encoding: ascii\n", "1 2 x"), "'x', not a number");
    expect_read_error(nrrd("encoding: ascii\n", "70000 " + std::string(59 * 2, ' ')), "does not fit");
    expect_read_error(nrrd("encoding: hex\n", "0g"), "not a hex digit");
    expect_read_error(nrrd("encoding: hex\n", "abc"), "truncated");
}

TEST(Nrrd, WiderTypesAreConverted) {
    const auto dir = temp_dir("nrrd-types");
    std::vector<double> d{-1.5, 0, 2.25, 1e6, 3, 4, 5, 6};
    write_file(dir / "d.nrrd", "NRRD0004\ntype: double\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n" +
                                   le_bytes(d));
    Volume v = read_volume((dir / "d.nrrd").string());
    EXPECT_EQ(v.type, VoxelType::Float32);
    EXPECT_DOUBLE_EQ(v.value_at(2), 2.25);
    std::vector<std::int32_t> i{-7, 0, 1, 2, 3, 4, 5, 30000};
    write_file(dir / "i.nrrd", "NRRD0004\ntype: int\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n" +
                                   le_bytes(i));
    v = read_volume((dir / "i.nrrd").string());
    EXPECT_EQ(v.type, VoxelType::Int16);
    EXPECT_EQ(v.min_max(), std::make_pair(-7.0, 30000.0));
    std::vector<std::uint32_t> u{0, 1, 2, 3, 4, 5, 6, 7};
    write_file(dir / "u.nrrd", "NRRD0004\ntype: uint\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n" +
                                   le_bytes(u));
    EXPECT_EQ(read_volume((dir / "u.nrrd").string()).type, VoxelType::UInt8);
}

TEST(Nrrd, SpacingFromAxisMinsAndMaxsAsTeemDoes) {
    const auto dir = temp_dir("nrrd-minmax");
    // cell-centred (teem's default): (max - min) / size; node-centred: / (size - 1)
    write_file(dir / "m.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 5 3\naxis mins: 0 0 0\n"
                               "axis maxs: 16 16 4.5\nencoding: raw\n\n" + std::string(75, '\1'));
    Volume v = read_volume((dir / "m.nrrd").string());
    EXPECT_DOUBLE_EQ(v.spacing[0], 3.2);
    EXPECT_DOUBLE_EQ(v.spacing[1], 3.2);
    EXPECT_DOUBLE_EQ(v.spacing[2], 1.5);
    write_file(dir / "n.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 5 3\ncenters: node cell node\n"
                               "axis mins: 0 0 0\naxis maxs: 16 16 4.5\nencoding: raw\n\n" + std::string(75, '\1'));
    v = read_volume((dir / "n.nrrd").string());
    EXPECT_DOUBLE_EQ(v.spacing[0], 4.0);
    EXPECT_DOUBLE_EQ(v.spacing[1], 3.2);
    EXPECT_DOUBLE_EQ(v.spacing[2], 2.25);
}

TEST(Nrrd, NonOrthogonalSpaceDirectionsWarn) {
    const auto dir = temp_dir("nrrd-shear");
    write_file(dir / "s.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nspace: left-posterior-superior\n"
                               "space directions: (1,0,0) (1,1,0) (0,0,2)\nencoding: raw\n\n" + std::string(8, '\1'));
    const Volume v = read_volume((dir / "s.nrrd").string());
    EXPECT_DOUBLE_EQ(v.spacing[1], std::sqrt(2.0));
    EXPECT_TRUE(has_warning(v, "not orthogonal (axes 0 and 1 meet at 45 degrees)"));
}

// --- dispatch ------------------------------------------------------------------------------------------------------

TEST(VolumeFormats, UnknownFormatListsWhatIsSupported) {
    const auto dir = temp_dir("unknown-format");
    write_file(dir / "x.bin", "just some bytes");
    expect_read_error(dir / "x.bin", "unknown volume format");
    expect_read_error(dir / "x.bin", "DICOM series");
    expect_read_error(dir / "x.bin", "VTK XML ImageData (.vti)");
    // recognised by content without a telling name
    write_file(dir / "volume.data", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n"
                                    "POINT_DATA 2\nSCALARS s unsigned_char\nLOOKUP_TABLE default\n3 4\n");
    EXPECT_EQ(read_volume((dir / "volume.data").string()).min_max(), std::make_pair(3.0, 4.0));
}

}  // namespace
}  // namespace vh::test::io

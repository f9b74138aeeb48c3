// Writes one small synthetic volume in every supported format and checks that each loads to identical values.
#include "io_test_helpers.hpp"

namespace vh::test::io {
namespace {

class RoundTrip : public ::testing::TestWithParam<VoxelType> {
protected:
    void SetUp() override {
        s = make_synthetic(GetParam());
        dir = temp_dir("io-roundtrip");
    }
    Volume load(const fs::path& p) { return read_volume(p.string()); }
    Synthetic s;
    fs::path dir;
};

TEST_P(RoundTrip, NrrdAttachedRawLittle) {
    const auto p = dir / "v.nrrd";
    write_file(p, nrrd_header(s, false) + "encoding: raw\n\n" + s.bytes(false));
    const Volume v = load(p);
    EXPECT_EQ(v.path, p.string());
    expect_matches(v, s, s.type);
}

TEST_P(RoundTrip, NrrdAttachedGzipBig) {
    const auto p = dir / "v.nrrd";
    write_file(p, nrrd_header(s, true) + "encoding: gzip\n\n" + gzip_bytes(s.bytes(true)));
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, NrrdDetachedGzipWithByteSkipAndLineSkip) {
    // line skip applies to the file, byte skip to the decompressed data (as in teem).
    write_file(dir / "v.raw.gz", "first line\nsecond\n" + gzip_bytes("0123456" + s.bytes(true)));
    const auto p = dir / "v.nhdr";
    write_file(p, nrrd_header(s, true) + "encoding: gz\nline skip: 2\nbyte skip: 7\ndata file: v.raw.gz\n");
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, NrrdSpaceDirectionsAndByteSkip) {
    write_file(dir / "v.raw", std::string(100, 'x') + s.bytes(false));
    const auto p = dir / "v.nhdr";
    write_file(p, "NRRD0005\ntype: " + nrrd_type(s.type) + "\ndimension: 3\nsizes: " + dims_text(s.dims) +
                      "\nspace: right-anterior-superior\nspace directions: (0.5,0,0) (0, 1.25, 0) (0,0,-2)\n"
                      "space origin: (1,2,3)\nkinds: domain domain domain\ncontent: test\nkey:=value\n"
                      "endian: little\nencoding: raw\nbyte skip: 100\ndata file: v.raw\n");
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, NrrdByteSkipMinusOneReadsTheEnd) {
    write_file(dir / "v.raw", std::string(33, '\0') + s.bytes(true));
    const auto p = dir / "v.nhdr";
    write_file(p, nrrd_header(s, true) + "encoding: raw\nbyte skip: -1\ndata file: v.raw\n");
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, NrrdDimension4WithLeadingAxisOfOne) {
    const auto p = dir / "v.nrrd";
    write_file(p, "NRRD0004\ntype: " + nrrd_type(s.type) + "\ndimension: 4\nsizes: 1 " + dims_text(s.dims) +
                      "\nspace directions: none (0.5,0,0) (0,1.25,0) (0,0,2)\nendian: little\nencoding: raw\n\n" +
                      s.bytes(false));
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, MetaImageLocal) {
    const auto p = dir / "v.mha";
    write_file(p, "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
                  "CompressedData = False\nDimSize = " + dims_text(s.dims) + "\nElementSpacing = " +
                      spacing_text(s.spacing) + "\nElementType = " + met_type(s.type) + "\nElementDataFile = LOCAL\n" +
                      s.bytes(false));
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, MetaImageDetachedCompressedBigEndian) {
    const std::string z = zlib_bytes(s.bytes(true));
    write_file(dir / "v.zraw", z);
    const auto p = dir / "v.mhd";
    write_file(p, "ObjectType = Image\nNDims = 3\nDimSize = " + dims_text(s.dims) + "\nElementSize = " +
                      spacing_text(s.spacing) + "\nElementByteOrderMSB = True\nCompressedData = True\n"
                      "CompressedDataSize = " + std::to_string(z.size()) + "\nElementType = " + met_type(s.type) +
                      "\nElementDataFile = v.zraw\n");
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, MetaImageHeaderSizeSkips) {
    write_file(dir / "v.raw", std::string(64, '\x7f') + s.bytes(false));
    const auto p = dir / "v.mhd";
    write_file(p, "NDims = 3\nDimSize = " + dims_text(s.dims) + "\nElementSpacing = " + spacing_text(s.spacing) +
                      "\nHeaderSize = 64\nElementType = " + met_type(s.type) + "\nElementDataFile = v.raw\n");
    expect_matches(load(p), s, s.type);
    write_file(p, "NDims = 3\nDimSize = " + dims_text(s.dims) + "\nElementSpacing = " + spacing_text(s.spacing) +
                      "\nHeaderSize = -1\nElementType = " + met_type(s.type) + "\nElementDataFile = v.raw\n");
    expect_matches(load(p), s, s.type);
}

// `info` shows the format each reader names; MetaImage named none ("format: unknown").
TEST_P(RoundTrip, MetaImageNamesItsFormat) {
    const auto p = dir / "v.mha";
    write_file(p, "NDims = 3\nDimSize = " + dims_text(s.dims) + "\nElementType = " + met_type(s.type) +
                      "\nElementDataFile = LOCAL\n" + s.bytes(false));
    EXPECT_EQ(load(p).format, "MetaImage (raw)");
    const std::string z = zlib_bytes(s.bytes(false));
    write_file(dir / "v.zraw", z);
    const auto q = dir / "v.mhd";
    write_file(q, "NDims = 3\nDimSize = " + dims_text(s.dims) + "\nCompressedData = True\nElementType = " +
                      met_type(s.type) + "\nElementDataFile = v.zraw\n");
    EXPECT_EQ(load(q).format, "MetaImage (zlib)");
}

TEST_P(RoundTrip, NiftiLittleEndian) {
    const auto p = dir / "v.nii";
    write_file(p, nifti_file(nifti_options_for(s), s.bytes(false)));
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, NiftiBigEndianGzip) {
    auto o = nifti_options_for(s);
    o.big_endian = true;
    const auto p = dir / "v.nii.gz";
    write_file(p, gzip_bytes(nifti_file(o, s.bytes(true))));
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, NiftiGzipWithSclSlopeGivesFloat) {
    auto o = nifti_options_for(s);
    o.scl_slope = 0.5f;
    o.scl_inter = -3.0f;
    const auto p = dir / "v.nii.gz";
    write_file(p, gzip_bytes(nifti_file(o, s.bytes(false))));
    expect_matches(load(p), s, VoxelType::Float32, 0.5, -3.0);
}

TEST_P(RoundTrip, NiftiIdentityScalingKeepsType) {
    auto o = nifti_options_for(s);
    o.scl_slope = 1.0f;
    o.scl_inter = 0.0f;
    const auto p = dir / "v.nii";
    write_file(p, nifti_file(o, s.bytes(false)));
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, NiftiDim4WithOneVolume) {
    auto o = nifti_options_for(s);
    o.dim[0] = 4;
    o.dim[4] = 1;
    const auto p = dir / "v.nii";
    write_file(p, nifti_file(o, s.bytes(false)));
    expect_matches(load(p), s, s.type);
}

TEST_P(RoundTrip, RawWithLayout) {
    const auto p = dir / "v.bin";
    write_file(p, std::string(16, '\1') + s.bytes(true));
    RawLayout layout;
    layout.dims = s.dims;
    layout.type = s.type;
    layout.spacing = s.spacing;
    layout.big_endian = true;
    layout.byte_skip = 16;
    const Volume v = read_volume(p.string(), layout);
    EXPECT_EQ(v.path, p.string());
    expect_matches(v, s, s.type);
}

TEST_P(RoundTrip, AllFormatsAgree) {
    const auto nrrd = dir / "a.nrrd";
    write_file(nrrd, nrrd_header(s, true) + "encoding: gzip\n\n" + gzip_bytes(s.bytes(true)));
    const auto mha = dir / "b.mha";
    write_file(mha, "NDims = 3\nDimSize = " + dims_text(s.dims) + "\nElementSpacing = " + spacing_text(s.spacing) +
                        "\nElementType = " + met_type(s.type) + "\nElementDataFile = LOCAL\n" + s.bytes(false));
    const auto nii = dir / "c.nii";
    write_file(nii, nifti_file(nifti_options_for(s), s.bytes(false)));
    const Volume a = load(nrrd), b = load(mha), c = load(nii);
    EXPECT_TRUE(a.data == b.data);
    EXPECT_TRUE(a.data == c.data);
    EXPECT_EQ(a.dims, c.dims);
}

INSTANTIATE_TEST_SUITE_P(Types, RoundTrip,
                         ::testing::Values(VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32),
                         [](const ::testing::TestParamInfo<VoxelType>& info) { return to_string(info.param); });

TEST(NrrdTypes, AcceptsNrrdSpellings) {
    const auto dir = temp_dir("io-types");
    const std::vector<std::pair<std::string, VoxelType>> spellings{
        {"uchar", VoxelType::UInt8},          {"unsigned char", VoxelType::UInt8}, {"uint8", VoxelType::UInt8},
        {"uint8_t", VoxelType::UInt8},        {"short", VoxelType::Int16},         {"short int", VoxelType::Int16},
        {"signed short", VoxelType::Int16},   {"int16", VoxelType::Int16},         {"int16_t", VoxelType::Int16},
        {"ushort", VoxelType::UInt16},        {"uint16", VoxelType::UInt16},       {"unsigned short", VoxelType::UInt16},
        {"unsigned short int", VoxelType::UInt16}, {"float", VoxelType::Float32}};
    for (const auto& [name, type] : spellings) {
        const Synthetic s = make_synthetic(type, {2, 2, 2});
        const auto p = dir / "t.nrrd";
        write_file(p, "NRRD0004\ntype: " + name + "\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n" +
                          s.bytes(false));
        const Volume v = read_volume(p.string());
        EXPECT_EQ(v.type, type) << name;
        EXPECT_EQ(v.value_at(7), s.expected_value(7)) << name;
    }
}

TEST(NrrdHeader, CrLfLinesAndNoEndianForBytes) {
    const auto dir = temp_dir("io-crlf");
    const Synthetic s = make_synthetic(VoxelType::UInt8);
    const auto p = dir / "v.nrrd";
    write_file(p, "NRRD0004\r\ntype: uint8\r\ndimension: 3\r\nsizes: 5 4 3\r\nspacings: 0.5 1.25 2\r\n"
                  "encoding: raw\r\n\r\n" + s.bytes(false));
    expect_matches(read_volume(p.string()), s, s.type);
}

TEST(NrrdHeader, NanSpacingMeansUnknownAndDefaultsToOne) {
    const auto dir = temp_dir("io-nan-spacing");
    const auto p = dir / "v.nrrd";
    write_file(p, "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspacings: nan 2 3\nencoding: raw\n\n" +
                      std::string(8, '\5'));
    const Volume v = read_volume(p.string());
    EXPECT_EQ(v.spacing, (std::array<double, 3>{1, 2, 3}));
}

TEST(Gzip, ConcatenatedMembersAreOneStream) {
    const auto dir = temp_dir("io-members");
    const Synthetic s = make_synthetic(VoxelType::UInt16);
    const std::string b = s.bytes(false);
    const auto p = dir / "v.nrrd";
    write_file(p, nrrd_header(s, false) + "encoding: gzip\n\n" + gzip_bytes(b.substr(0, 50)) + gzip_bytes(b.substr(50)));
    expect_matches(read_volume(p.string()), s, s.type);
}

}  // namespace
}  // namespace vh::test::io

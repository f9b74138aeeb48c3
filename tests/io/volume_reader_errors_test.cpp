// Bad input: every malformed, truncated or unsupported file must give one clear InputError naming the file.
#include "io_test_helpers.hpp"

namespace vh::test::io {
namespace {

class ReaderErrors : public ::testing::Test {
protected:
    void SetUp() override {
        dir = temp_dir("io-errors");
        s = make_synthetic(VoxelType::UInt16);
    }
    // An attached NRRD with the standard header plus `extra` lines, then `payload`.
    fs::path nrrd(const std::string& extra, const std::string& payload, const std::string& name = "v.nrrd") {
        const auto p = dir / name;
        write_file(p, nrrd_header(s, false) + extra + "\n" + payload);
        return p;
    }
    // A NRRD header of the given lines (after the magic) followed by 8 bytes of data.
    fs::path nrrd_lines(const std::string& lines) {
        const auto p = dir / "h.nrrd";
        write_file(p, "NRRD0004\n" + lines + "\n" + std::string(8, '\0'));
        return p;
    }
    fs::path file(const std::string& name, const std::string& bytes) {
        write_file(dir / name, bytes);
        return dir / name;
    }
    fs::path dir;
    Synthetic s;
};

// --- truncated / size mismatch ---------------------------------------------------------------------

TEST_F(ReaderErrors, NrrdRawTruncated) {
    const std::string b = s.bytes(false);
    expect_read_error(nrrd("encoding: raw\n", b.substr(0, b.size() - 3)), "truncated");
}

TEST_F(ReaderErrors, NrrdRawPayloadTooBig) {
    expect_read_error(nrrd("encoding: raw\n", s.bytes(false) + "xx"), "header says 120");
}

TEST_F(ReaderErrors, NrrdDetachedDataFileTooBigNamesBothFiles) {
    file("v.raw", s.bytes(false) + std::string(10, '\0'));
    const auto h = file("v.nhdr", nrrd_header(s, false) + "encoding: raw\ndata file: v.raw\n");
    expect_read_error(h, "file holds 130 data bytes, header says 120");
    expect_read_error(h, (dir / "v.raw").string());
}

TEST_F(ReaderErrors, NrrdDetachedDataFileTooSmall) {
    file("v.raw", s.bytes(false).substr(0, 100));
    expect_read_error(file("v.nhdr", nrrd_header(s, false) + "encoding: raw\ndata file: v.raw\n"), "truncated");
}

TEST_F(ReaderErrors, NrrdByteSkipPastEnd) {
    file("v.raw", s.bytes(false));
    expect_read_error(file("v.nhdr", nrrd_header(s, false) + "encoding: raw\nbyte skip: 500\ndata file: v.raw\n"),
                      "truncated");
}

TEST_F(ReaderErrors, NrrdByteSkipMinusOneFileTooSmall) {
    file("v.raw", s.bytes(false).substr(0, 10));
    expect_read_error(file("v.nhdr", nrrd_header(s, false) + "encoding: raw\nbyte skip: -1\ndata file: v.raw\n"),
                      "truncated");
}

TEST_F(ReaderErrors, NrrdGzipTruncatedStream) {
    const std::string z = gzip_bytes(s.bytes(false));
    expect_read_error(nrrd("encoding: gzip\n", z.substr(0, z.size() / 2)), "truncated");
}

TEST_F(ReaderErrors, NrrdGzipDecompressesToTooLittle) {
    const std::string b = s.bytes(false);
    expect_read_error(nrrd("encoding: gzip\n", gzip_bytes(b.substr(0, 100))), "truncated");
}

TEST_F(ReaderErrors, NrrdGzipDecompressesToTooMuch) {
    expect_read_error(nrrd("encoding: gzip\n", gzip_bytes(s.bytes(false) + "extra")), "longer than expected");
}

TEST_F(ReaderErrors, NrrdGzipCorruptStream) {
    std::string z = gzip_bytes(s.bytes(false));
    for (std::size_t i = 10; i < z.size() - 8; ++i) z[i] = static_cast<char>(z[i] ^ 0x5a);
    expect_read_error(nrrd("encoding: gzip\n", z), "corrupt");
}

TEST_F(ReaderErrors, NrrdGzipNotCompressedAtAll) {
    expect_read_error(nrrd("encoding: gzip\n", s.bytes(false)), "corrupt");
}

TEST_F(ReaderErrors, NrrdGzipTrailingGarbage) {
    expect_read_error(nrrd("encoding: gzip\n", gzip_bytes(s.bytes(false)) + "garbage"), "trailing");
}

TEST_F(ReaderErrors, NrrdGzipByteSkipMinusOneRejected) {
    expect_read_error(nrrd("encoding: gzip\nbyte skip: -1\n", gzip_bytes(s.bytes(false))), "byte skip");
}

// --- unsupported / unknown -------------------------------------------------------------------------

TEST_F(ReaderErrors, NrrdUnsupportedTypes) {
    // double, int, uint, int8, int64 ... are read since issue 13 (converted, see stored_type.hpp)
    for (const std::string t : {"block", "wibble", "complex"})
        expect_read_error(nrrd_lines("type: " + t + "\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n"),
                          "unsupported type '" + t + "'");
}

TEST_F(ReaderErrors, NrrdUnsupportedEncodings) {
    // bzip2, hex and ascii are read since issue 13 (io/nrrd_encodings.hpp)
    for (const std::string e : {"zrl", "lzma"})
        expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: " + e + "\n"),
                          "unsupported encoding '" + e + "'");
}

TEST_F(ReaderErrors, NrrdNotThreeDimensional) {
    expect_read_error(nrrd_lines("type: uchar\ndimension: 2\nsizes: 2 4\nencoding: raw\n"), "only 3D");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 4\nsizes: 3 2 2 2\nencoding: raw\n"), "only 3D");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2\nencoding: raw\n"), "sizes");
}

TEST_F(ReaderErrors, NrrdBadMagic) { expect_read_error(file("x.nrrd", "P5\n2 2\n255\n...."), "not a NRRD"); }

TEST_F(ReaderErrors, NrrdMultipleDataFilesUnsupported) {
    expect_read_error(file("x.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"
                                     "data file: slice%03d.raw 1 2 1\n"),
                      "multiple data files");
}

// --- sizes ---------------------------------------------------------------------------------------------

TEST_F(ReaderErrors, NrrdSizesOverflow) {
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\nencoding: raw\n"),
                      "overflow");
}

TEST_F(ReaderErrors, NrrdSizesTooLargeForMemory) {
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n"),
                      "limit");
    // Also through gzip, before any allocation.
    expect_read_error(nrrd_lines("type: float\ndimension: 3\nsizes: 1000 1000 1000\nendian: little\nencoding: gzip\n"),
                      "cannot hold");
}

TEST_F(ReaderErrors, NrrdNonNumericAndNegativeSizes) {
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 two 2\nencoding: raw\n"), "not a whole number");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 -2 2\nencoding: raw\n"), "positive");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 0 2\nencoding: raw\n"), "positive");
    expect_read_error(nrrd_lines("type: uchar\ndimension: three\nsizes: 2 2 2\nencoding: raw\n"), "dimension");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2 99999999999999999999\nencoding: raw\n"),
                      "not a whole number");
}

TEST_F(ReaderErrors, NrrdBadSpacing) {
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2 2\nspacings: 1 0 1\nencoding: raw\n"), "spacing");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2 2\nspacings: 1 x 1\nencoding: raw\n"),
                      "spacings");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0,0) (0,1,0)\n"
                                 "encoding: raw\n"),
                      "space directions");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2 2\nspace directions: (1,0,0) (0,a,0) "
                                 "(0,0,1)\nencoding: raw\n"),
                      "space directions");
}

// --- missing things ------------------------------------------------------------------------------------

TEST_F(ReaderErrors, NrrdMissingRequiredFields) {
    expect_read_error(nrrd_lines("dimension: 3\nsizes: 2 2 2\nencoding: raw\n"), "missing required field 'type'");
    expect_read_error(nrrd_lines("type: uchar\nsizes: 2 2 2\nencoding: raw\n"), "missing required field 'dimension'");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nencoding: raw\n"), "missing required field 'sizes'");
    expect_read_error(nrrd_lines("type: uchar\ndimension: 3\nsizes: 2 2 2\n"), "missing required field 'encoding'");
    expect_read_error(nrrd_lines("type: short\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"),
                      "missing required field 'endian'");
}

TEST_F(ReaderErrors, NrrdMissingDataFileNamesHeaderAndDataFile) {
    const auto h = file("v.nhdr", nrrd_header(s, false) + "encoding: raw\ndata file: nowhere.raw\n");
    expect_read_error(h, "no such file");
    expect_read_error(h, "nowhere.raw");
}

TEST_F(ReaderErrors, MissingFileAndDirectory) {
    expect_read_error(dir / "absent.nrrd", "no such file");
    expect_read_error(dir / "absent.nii.gz", "no such file");
    expect_read_error(dir / "absent.mha", "no such file");
    fs::create_directories(dir / "d.nrrd");
    expect_read_error(dir / "d.nrrd", "directory");
}

TEST_F(ReaderErrors, NrrdAttachedWithoutBlankLine) {
    expect_read_error(file("x.nrrd", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n"), "no data");
}

TEST_F(ReaderErrors, EmptyFile) {
    expect_read_error(file("e.nrrd", ""), "not a NRRD");
    expect_read_error(file("e.nii", ""), "not a NIfTI");
    expect_read_error(file("e.mha", ""), "MetaImage");
}

// --- NaN / Inf ---------------------------------------------------------------------------------------------

TEST_F(ReaderErrors, FloatNanAndInfRejected) {
    Synthetic f = make_synthetic(VoxelType::Float32);
    for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity()}) {
        std::string b = f.host_bytes;
        std::memcpy(b.data() + 4 * 17, &bad, 4);
        const auto p = dir / "f.nrrd";
        write_file(p, nrrd_header(f, false) + "encoding: raw\n\n" + b);
        expect_read_error(p, "voxel 17 is NaN or infinite");
        auto o = nifti_options_for(f);
        const auto n = dir / "f.nii.gz";
        write_file(n, gzip_bytes(nifti_file(o, b)));
        expect_read_error(n, "NaN");
    }
}

TEST_F(ReaderErrors, NiftiScalingOverflowToInfRejected) {
    auto o = nifti_options_for(s);
    o.scl_slope = 3e38f;
    expect_read_error(file("s.nii", nifti_file(o, s.bytes(false))), "infinite");
}

// --- MetaImage -----------------------------------------------------------------------------------------

std::string mha_header(const std::string& dims, const std::string& type, const std::string& extra = "") {
    return "ObjectType = Image\nNDims = 3\nDimSize = " + dims + "\nElementType = " + type + "\n" + extra +
           "ElementDataFile = LOCAL\n";
}

TEST_F(ReaderErrors, MetaImageTruncatedAndTooBig) {
    const std::string b = s.bytes(false);
    expect_read_error(file("t.mha", mha_header("5 4 3", "MET_USHORT") + b.substr(0, 50)), "truncated");
    expect_read_error(file("t.mha", mha_header("5 4 3", "MET_USHORT") + b + "zz"), "header says 120");
}

TEST_F(ReaderErrors, MetaImageCompressedTruncatedAndCorrupt) {
    const std::string z = zlib_bytes(s.bytes(false));
    const std::string h = mha_header("5 4 3", "MET_USHORT", "CompressedData = True\n");
    expect_read_error(file("c.mha", h + z.substr(0, z.size() - 10)), "truncated");
    std::string bad = z;
    for (std::size_t i = 2; i < bad.size(); ++i) bad[i] = static_cast<char>(bad[i] ^ 0x33);
    expect_read_error(file("c.mha", h + bad), "corrupt");
    expect_read_error(file("c.mha", h + zlib_bytes(s.bytes(false) + "more")), "longer than expected");
}

TEST_F(ReaderErrors, MetaImageUnsupported) {
    expect_read_error(file("u.mha", mha_header("5 4 3", "MET_DOUBLE")), "unsupported ElementType 'MET_DOUBLE'");
    expect_read_error(file("u.mha", mha_header("5 4 3", "MET_INT")), "unsupported ElementType");
    expect_read_error(file("u.mha", mha_header("5 4 3", "MET_UCHAR", "ElementNumberOfChannels = 3\n")), "multi-channel");
    expect_read_error(file("u.mha", mha_header("5 4 3", "MET_UCHAR", "BinaryData = False\n")), "ASCII");
    expect_read_error(file("u.mha", "NDims = 2\nDimSize = 5 4\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"),
                      "only 3D");
    expect_read_error(file("u.mhd", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_UCHAR\n"
                                    "ElementDataFile = LIST\nslice1.raw\n"),
                      "multiple data files");
}

TEST_F(ReaderErrors, MetaImageMissingAndBadKeys) {
    expect_read_error(file("m.mha", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_UCHAR\n"), "ElementDataFile");
    expect_read_error(file("m.mha", "NDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"), "DimSize");
    expect_read_error(file("m.mha", "NDims = 3\nDimSize = 5 4 3\nElementDataFile = LOCAL\n"), "ElementType");
    expect_read_error(file("m.mha", "DimSize = 5 4 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"), "NDims");
    expect_read_error(file("m.mha", mha_header("5 x 3", "MET_UCHAR")), "not a whole number");
    expect_read_error(file("m.mha", mha_header("5 -4 3", "MET_UCHAR")), "positive");
    expect_read_error(file("m.mha", mha_header("4294967296 4294967296 4294967296", "MET_UCHAR")), "overflow");
    expect_read_error(file("m.mha", mha_header("100000 100000 100000", "MET_UCHAR")), "limit");
    expect_read_error(file("m.mha", mha_header("5 4 3", "MET_UCHAR", "ElementSpacing = 1 0 1\n")), "spacing");
    expect_read_error(file("m.mha", mha_header("5 4 3", "MET_UCHAR", "CompressedData = Maybe\n")), "True or False");
}

TEST_F(ReaderErrors, MetaImageMissingDataFile) {
    const auto h = file("m.mhd", "NDims = 3\nDimSize = 5 4 3\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n");
    expect_read_error(h, "no such file");
    expect_read_error(h, "gone.raw");
}

// --- NIfTI ------------------------------------------------------------------------------------------------

TEST_F(ReaderErrors, NiftiTruncatedAndTooBig) {
    const std::string full = nifti_file(nifti_options_for(s), s.bytes(false));
    expect_read_error(file("t.nii", full.substr(0, full.size() - 1)), "truncated");
    expect_read_error(file("t.nii", full.substr(0, 200)), "truncated header");
    expect_read_error(file("t.nii", full + "zz"), "header says 120");
    const std::string z = gzip_bytes(full);
    expect_read_error(file("t.nii.gz", z.substr(0, z.size() / 2)), "truncated");
    expect_read_error(file("t.nii.gz", gzip_bytes(full.substr(0, full.size() - 4))), "truncated");
    expect_read_error(file("t.nii.gz", gzip_bytes(full + "tail")), "longer than expected");
    expect_read_error(file("t.nii.gz", gzip_bytes(full.substr(0, 100))), "truncated");
}

TEST_F(ReaderErrors, NiftiCorruptGzip) {
    std::string z = gzip_bytes(nifti_file(nifti_options_for(s), s.bytes(false)));
    for (std::size_t i = 12; i < z.size() - 8; ++i) z[i] = static_cast<char>(~z[i]);
    expect_read_error(file("c.nii.gz", z), "corrupt");
}

TEST_F(ReaderErrors, NiftiUnsupportedDatatypes) {
    // int32, float64, int8, uint32 are read since issue 13 (converted, see stored_type.hpp)
    for (const int code : {128, 1, 32, 2304}) {
        auto o = nifti_options_for(s);
        o.datatype = static_cast<std::int16_t>(code);
        expect_read_error(file("d.nii", nifti_file(o, s.bytes(false))), "unsupported datatype");
    }
}

TEST_F(ReaderErrors, NiftiBadHeader) {
    auto o = nifti_options_for(s);
    o.sizeof_hdr = 123;
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "sizeof_hdr");
    o = nifti_options_for(s);
    o.magic = "ni1";
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "two-file");
    o = nifti_options_for(s);
    o.magic = "";
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "magic");
    o = nifti_options_for(s);
    o.dim[0] = 2;
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "only 3D");
    o = nifti_options_for(s);
    o.dim[0] = 5;  // 4D files are read since issue 13 (one volume, --volume-index); 5D are not
    o.dim[5] = 2;
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "only 3D");
    o = nifti_options_for(s);
    o.dim[2] = -4;
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "positive");
    o = nifti_options_for(s);
    o.vox_offset = 100;
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "vox_offset");
    o = nifti_options_for(s);
    o.vox_offset = 400;
    expect_read_error(file("h.nii", nifti_file(o, s.bytes(false))), "truncated");
}

TEST_F(ReaderErrors, NiftiZeroOrNanSpacingIsAnError) {
    for (const float bad : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
        auto o = nifti_options_for(s);
        o.pixdim[1] = bad;
        expect_read_error(file("p.nii", nifti_file(o, s.bytes(false))), "pixdim[2]");
    }
}

TEST_F(ReaderErrors, NiftiHugeDimsRejectedBeforeAllocation) {
    auto o = nifti_options_for(s);
    o.datatype = 16;
    o.dim = {3, 32767, 32767, 32767, 1, 1, 1, 1};
    expect_read_error(file("big.nii", nifti_file(o, "")), "limit");
    o.dim = {3, 2000, 2000, 1000, 1, 1, 1, 1};
    expect_read_error(file("big.nii.gz", gzip_bytes(nifti_file(o, ""))), "cannot hold");
}

// --- raw and dispatch --------------------------------------------------------------------------------------

TEST_F(ReaderErrors, UnknownExtensionWithoutLayout) {
    const auto p = file("v.dat", s.bytes(false));
    expect_read_error(p, "unknown volume format");
}

TEST_F(ReaderErrors, RawSizeMismatchAndBadLayout) {
    const auto p = file("v.bin", s.bytes(false));
    RawLayout layout;
    layout.dims = {5, 4, 3};
    layout.type = VoxelType::UInt16;
    auto read = [&](const RawLayout& l) { return [&p, l] { (void)read_volume(p.string(), l); }; };
    RawLayout small = layout;
    small.dims = {5, 4, 2};
    expect_input_error(read(small), p.string(), "header says 80");
    RawLayout big = layout;
    big.dims = {5, 4, 4};
    expect_input_error(read(big), p.string(), "truncated");
    RawLayout skip = layout;
    skip.byte_skip = 2;
    expect_input_error(read(skip), p.string(), "truncated");
    RawLayout neg = layout;
    neg.dims = {5, -4, 3};
    expect_input_error(read(neg), p.string(), "positive");
    RawLayout huge = layout;
    huge.dims = {std::int64_t{1} << 40, std::int64_t{1} << 40, 2};
    expect_input_error(read(huge), p.string(), "overflow");
    RawLayout spacing = layout;
    spacing.spacing = {1, -1, 1};
    expect_input_error(read(spacing), p.string(), "spacing");
    EXPECT_EQ(read_volume(p.string(), layout).value_at(3), s.expected_value(3));  // the right layout loads
}

}  // namespace
}  // namespace vh::test::io

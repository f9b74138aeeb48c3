// Robustness: truncated and randomly corrupted files of every format either load or throw InputError, never crash.
#include <random>

#include "io_test_helpers.hpp"

namespace vh::test::io {
namespace {

// Reads `bytes` written as `name`; anything but success or InputError fails the test.
void load_or_input_error(const fs::path& p, const std::string& bytes, const std::string& what) {
    write_file(p, bytes);
    try {
        const Volume v = read_volume(p.string());
        EXPECT_EQ(v.data.size(), static_cast<std::size_t>(v.voxel_count()) * voxel_size(v.type)) << what;
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(p.string(), 0), 0u) << what << ": " << e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << what << ": unexpected exception " << e.what();
    }
}

std::vector<std::pair<std::string, std::string>> sample_files() {
    Synthetic s = make_synthetic(VoxelType::Int16, {6, 5, 4});
    auto o = nifti_options_for(s);
    o.scl_slope = 2;
    return {
        {"a.nrrd", nrrd_header(s, true) + "encoding: raw\n\n" + s.bytes(true)},
        {"b.nrrd", nrrd_header(s, false) + "encoding: gzip\n\n" + gzip_bytes(s.bytes(false))},
        {"c.mha", "NDims = 3\nDimSize = 6 5 4\nElementSpacing = 1 2 3\nElementType = MET_SHORT\nCompressedData = True\n"
                  "ElementDataFile = LOCAL\n" + zlib_bytes(s.bytes(false))},
        {"d.nii", nifti_file(o, s.bytes(false))},
        {"e.nii.gz", gzip_bytes(nifti_file(nifti_options_for(s), s.bytes(false)))},
    };
}

TEST(ReaderRobustness, EveryTruncationIsHandled) {
    const auto dir = temp_dir("io-trunc");
    for (const auto& [name, bytes] : sample_files()) {
        for (std::size_t len = 0; len < bytes.size(); len += (len < 400 ? 1 : 7))
            load_or_input_error(dir / name, bytes.substr(0, len), name + " cut to " + std::to_string(len));
    }
}

TEST(ReaderRobustness, RandomByteCorruptionIsHandled) {
    const auto dir = temp_dir("io-mutate");
    std::mt19937 rng(12345);
    for (const auto& [name, bytes] : sample_files()) {
        for (int trial = 0; trial < 400; ++trial) {
            std::string b = bytes;
            const int flips = 1 + static_cast<int>(rng() % 4);
            for (int f = 0; f < flips; ++f) {
                // Bias toward the header, where the interesting fields are.
                const std::size_t limit = (rng() % 2) ? std::min<std::size_t>(b.size(), 360) : b.size();
                b[rng() % limit] = static_cast<char>(rng());
            }
            load_or_input_error(dir / name, b, name + " trial " + std::to_string(trial));
        }
    }
}

}  // namespace
}  // namespace vh::test::io

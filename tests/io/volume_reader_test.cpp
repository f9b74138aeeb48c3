// Loads the shipped volumes and every dataset of the datasets folder (MANIFEST.md; label `datasets`) through its header and checks dims, spacing, type and range.
#include <numeric>

#include "io_test_helpers.hpp"

namespace vh::test::io {
namespace {

struct DatasetCase {
    std::string file;
    std::array<std::int64_t, 3> dims;
    std::array<double, 3> spacing;
    VoxelType type;
    double lo, hi, mean;
};

class DatasetTest : public ::testing::TestWithParam<DatasetCase> {};

double sum_of(const Volume& v) {
    double s = 0;
    for (std::int64_t i = 0; i < v.voxel_count(); ++i) s += v.value_at(i);
    return s;
}

TEST_P(DatasetTest, LoadsWithManifestProperties) {
    VISHIST_REQUIRE_DATASETS();
    const DatasetCase& c = GetParam();
    const std::string path = shared_data(c.file).string();
    const Volume v = read_volume(path);
    EXPECT_EQ(v.path, path);
    EXPECT_EQ(v.dims, c.dims);
    for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(v.spacing[a], c.spacing[a]) << "axis " << a;
    EXPECT_EQ(v.type, c.type);
    const auto [lo, hi] = v.min_max();
    EXPECT_EQ(lo, c.lo);
    EXPECT_EQ(hi, c.hi);
    EXPECT_NEAR(sum_of(v) / static_cast<double>(v.voxel_count()), c.mean, 0.006);
}

INSTANTIATE_TEST_SUITE_P(
    Datasets, DatasetTest,
    ::testing::Values(
        DatasetCase{"cthead/CThead.nhdr", {256, 256, 113}, {1, 1, 2}, VoxelType::Int16, 0, 3272, 379.54},
        DatasetCase{"engine/engine.nhdr", {256, 256, 128}, {1, 1, 1}, VoxelType::UInt8, 0, 255, 20.69},
        DatasetCase{"engine/engine.nii.gz", {256, 256, 128}, {1, 1, 1}, VoxelType::UInt8, 0, 255, 20.69},
        DatasetCase{"mri_colin27/ch2.nhdr", {181, 217, 181}, {1, 1, 1}, VoxelType::UInt8, 0, 254, 44.61},
        DatasetCase{"mri_colin27/ch2.nii.gz", {181, 217, 181}, {1, 1, 1}, VoxelType::UInt8, 0, 254, 44.61},
        DatasetCase{"neghip/neghip.nhdr", {66, 66, 66}, {1, 1, 1}, VoxelType::UInt8, 0, 255, 16.78},
        DatasetCase{"lidc2_chest_ct/LIDC2.nhdr", {256, 256, 133}, {1.40625, 1.40625, 2.5}, VoxelType::UInt8, 0, 255,
                    7.05},
        DatasetCase{"headsq_quarter_mri/headsq_quarter.nhdr", {64, 64, 93}, {3.2, 3.2, 1.5}, VoxelType::Int16, 0,
                    3926, 507.69}),
    [](const ::testing::TestParamInfo<DatasetCase>& info) {
        std::string name = info.param.file;
        for (char& ch : name)
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
        return name;
    });

// The volumes shipped in data/ (data/README.md) load with the properties their provenance states.
TEST(ShippedData, LoadWithTheirStatedProperties) {
    for (const DatasetCase& c : {DatasetCase{"data/neghip.nhdr", {66, 66, 66}, {1, 1, 1}, VoxelType::UInt8, 0, 255, 16.78},
                                 DatasetCase{"data/headsq_quarter.nhdr", {64, 64, 93}, {3.2, 3.2, 1.5}, VoxelType::Int16, 0,
                                             3926, 507.69},
                                 DatasetCase{"data/engine_crop.nhdr", {64, 64, 64}, {1, 1, 1}, VoxelType::UInt8, 0, 255,
                                             60.1336}}) {
        const Volume v = read_volume((project_dir() / c.file).string());
        EXPECT_EQ(v.dims, c.dims) << c.file;
        for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(v.spacing[a], c.spacing[a]) << c.file;
        EXPECT_EQ(v.type, c.type) << c.file;
        const auto [lo, hi] = v.min_max();
        EXPECT_EQ(lo, c.lo) << c.file;
        EXPECT_EQ(hi, c.hi) << c.file;
        EXPECT_NEAR(sum_of(v) / static_cast<double>(v.voxel_count()), c.mean, 0.006) << c.file;
    }
}

// The NRRD and the NIfTI copy of the same scan hold byte-identical voxels.
void expect_same_voxels(const std::string& a, const std::string& b) {
    const Volume va = read_volume(shared_data(a).string());
    const Volume vb = read_volume(shared_data(b).string());
    ASSERT_EQ(va.dims, vb.dims);
    ASSERT_EQ(va.type, vb.type);
    EXPECT_EQ(sum_of(va), sum_of(vb));
    EXPECT_TRUE(va.data == vb.data);
}

TEST(DatasetsEquality, EngineNhdrMatchesNiftiGz) {
    VISHIST_REQUIRE_DATASETS();
    expect_same_voxels("engine/engine.nhdr", "engine/engine.nii.gz");
}
TEST(DatasetsEquality, Colin27NhdrMatchesNiftiGz) {
    VISHIST_REQUIRE_DATASETS();
    expect_same_voxels("mri_colin27/ch2.nhdr", "mri_colin27/ch2.nii.gz");
}

// CThead is stored big-endian: spot values must come out in host order (a wrong swap gives values > 3272 or < 0).
TEST(DatasetsEquality, CtheadBigEndianVoxelsAreInRange) {
    VISHIST_REQUIRE_DATASETS();
    const Volume v = read_volume(shared_data("cthead/CThead.nhdr").string());
    std::int64_t nonzero = 0;
    for (std::int64_t i = 0; i < v.voxel_count(); i += 997) {
        const double x = v.value_at(i);
        ASSERT_GE(x, 0);
        ASSERT_LE(x, 3272);
        nonzero += x != 0;
    }
    EXPECT_GT(nonzero, 100);
}

// The first voxels of engine.nii.gz's payload are the first bytes of engine.raw (the NIfTI vox_offset is honoured).
TEST(DatasetsEquality, EngineRawLayoutMatches) {
    VISHIST_REQUIRE_DATASETS();
    RawLayout layout;
    layout.dims = {256, 256, 128};
    layout.type = VoxelType::UInt8;
    const Volume raw = read_volume(shared_data("engine/engine.raw").string(), layout);
    const Volume nii = read_volume(shared_data("engine/engine.nii.gz").string());
    EXPECT_TRUE(raw.data == nii.data);
}

}  // namespace
}  // namespace vh::test::io

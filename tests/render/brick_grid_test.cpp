// The min/max brick grid built on the device (kernels/brick_grid.cl) against its CPU reference, and the footprint it
// promises: every trilinear or nearest sample inside a brick reads values within the brick's range.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/brick_grid.hpp"
#include "render/device_volume.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

template <typename T>
Volume random_volume(VoxelType type, std::array<std::int64_t, 3> dims, double lo, double hi, unsigned seed) {
    Volume v;
    v.path = "random";
    v.dims = dims;
    v.type = type;
    v.data.resize(static_cast<std::size_t>(v.voxel_count()) * sizeof(T));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(lo, hi);
    for (std::int64_t i = 0; i < v.voxel_count(); ++i) {
        const T t = static_cast<T>(value(rng));
        std::memcpy(v.data.data() + i * sizeof(T), &t, sizeof(T));
    }
    return v;
}

void expect_grid_matches_reference(const Volume& volume, int brick) {
    const auto device = upload_volume(test::runtime(), volume);
    const auto grid = device->brick_grid(brick);
    EXPECT_EQ(grid->bricks, brick_counts(volume.dims, brick));
    const std::vector<float> got = read_brick_grid(test::runtime(), *grid);
    const std::vector<float> want = brick_grid_reference(volume, brick);
    ASSERT_EQ(got.size(), want.size());
    EXPECT_EQ(got, want) << volume.path << " brick " << brick;
    // One grid per volume: asking again returns the same build.
    EXPECT_EQ(device->brick_grid(brick).get(), grid.get());
}

TEST(BrickGrid, CountsCoverTheCellsOfEachAxis) {
    EXPECT_EQ(brick_counts({66, 66, 66}, 8), (std::array<int, 3>{9, 9, 9}));  // 65 cells
    EXPECT_EQ(brick_counts({65, 17, 1}, 8), (std::array<int, 3>{8, 2, 1}));   // 64 cells, 16 cells, one voxel
    EXPECT_EQ(brick_counts({2, 9, 10}, 8), (std::array<int, 3>{1, 1, 2}));
    EXPECT_EQ(brick_counts({256, 256, 113}, 16), (std::array<int, 3>{16, 16, 7}));
}

TEST(BrickGrid, DeviceGridEqualsTheCpuReference) {
    for (const char* name : {"data/neghip.nhdr", "data/headsq_quarter.nhdr", "data/engine_crop.nhdr"}) {
        const Volume volume = read_volume((test::project_dir() / name).string());
        for (int brick : {8, 16}) expect_grid_matches_reference(volume, brick);
    }
    expect_grid_matches_reference(random_volume<std::int16_t>(VoxelType::Int16, {17, 9, 1}, -3000, 3000, 1), 8);
    expect_grid_matches_reference(random_volume<std::uint16_t>(VoxelType::UInt16, {33, 1, 12}, 0, 60000, 2), 4);
    expect_grid_matches_reference(random_volume<float>(VoxelType::Float32, {10, 11, 12}, -1.5, 2.5, 3), 8);
    expect_grid_matches_reference(random_volume<std::uint8_t>(VoxelType::UInt8, {1, 1, 1}, 0, 255, 4), 8);
}

TEST(BrickGrid, EverySampleInsideABrickReadsValuesWithinItsRange) {
    // Footprint: a trilinear sample at c reads voxels floor(clamp(c)) and +1 (clamp-to-edge); a nearest one
    // floor(c + 1/2). The brick of c per axis is floor(c / brick) clamped to the grid.
    const Volume volume = random_volume<std::int16_t>(VoxelType::Int16, {19, 8, 11}, -500, 500, 5);
    const int brick = 4;
    const std::vector<float> grid = brick_grid_reference(volume, brick);
    const std::array<int, 3> nb = brick_counts(volume.dims, brick);
    std::mt19937 rng(9);
    for (int trial = 0; trial < 20000; ++trial) {
        std::array<double, 3> c{};
        std::array<int, 3> j{};
        std::array<std::int64_t, 3> t0{}, t1{}, nearest{};
        for (int a = 0; a < 3; ++a) {
            const double n = static_cast<double>(volume.dims[a]);
            c[a] = std::uniform_real_distribution<double>(-0.5, n - 0.5)(rng);
            if (trial % 7 == 0) c[a] = std::round(c[a] * 2) / 2;  // cell edges and ties
            c[a] = std::clamp(c[a], -0.5, n - 0.5);
            j[a] = std::clamp(static_cast<int>(std::floor(c[a] / brick)), 0, nb[a] - 1);
            const double cc = std::clamp(c[a], 0.0, n - 1);
            t0[a] = std::min(static_cast<std::int64_t>(cc), std::max<std::int64_t>(volume.dims[a] - 2, 0));
            t1[a] = std::min(t0[a] + 1, volume.dims[a] - 1);
            nearest[a] = std::clamp(static_cast<std::int64_t>(std::floor(c[a] + 0.5)), std::int64_t{0},
                                    volume.dims[a] - 1);
        }
        const std::size_t index = 2 * (j[0] + static_cast<std::size_t>(nb[0]) * (j[1] + nb[1] * j[2]));
        const double lo = grid[index], hi = grid[index + 1];
        for (int corner = 0; corner < 8; ++corner) {
            const double v = volume.value(corner & 1 ? t1[0] : t0[0], corner & 2 ? t1[1] : t0[1],
                                          corner & 4 ? t1[2] : t0[2]);
            ASSERT_GE(v, lo) << "trial " << trial;
            ASSERT_LE(v, hi) << "trial " << trial;
        }
        const double v = volume.value(nearest[0], nearest[1], nearest[2]);
        ASSERT_GE(v, lo) << "trial " << trial;
        ASSERT_LE(v, hi) << "trial " << trial;
    }
}

}  // namespace
}  // namespace vh

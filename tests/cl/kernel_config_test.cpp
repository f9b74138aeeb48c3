// KernelConfig is the one place of every tuning value: the -D defines and the launch ranges it yields.
#include <gtest/gtest.h>

#include <string>

#include "cl/kernel_config.hpp"

namespace vh {
namespace {

Volume small_volume(VoxelType type) {
    Volume v;
    v.dims = {10, 20, 30};
    v.type = type;
    return v;
}

bool has(const std::string& options, const std::string& define) {
    return (" " + options + " ").find(" " + define + " ") != std::string::npos;
}

TEST(KernelConfig, CpuDefaultMarchesEightByEightTilesInOneItemGroups) {
    const KernelConfig cpu = default_kernel_config("CPU");
    EXPECT_EQ(cpu.group_width, 1);
    EXPECT_EQ(cpu.group_height, 1);
    EXPECT_EQ(cpu.tile_width, 8);
    EXPECT_EQ(cpu.tile_height, 8);
    const KernelConfig gpu = default_kernel_config("GPU");
    EXPECT_EQ(gpu.group_width, 8);
    EXPECT_EQ(gpu.tile_width, 1);
}

TEST(KernelConfig, VisibilityDefinesFollowTheConfig) {
    KernelConfig c = default_kernel_config("CPU");
    const std::string o = visibility_build_options(small_volume(VoxelType::Int16), Interpolation::Nearest, c);
    EXPECT_TRUE(has(o, "-DVOXEL_T=short")) << o;
    EXPECT_TRUE(has(o, "-DVH_NEAREST=1")) << o;
    EXPECT_TRUE(has(o, "-DVH_DOUBLE=1")) << o;
    EXPECT_TRUE(has(o, "-DVH_INDEX_T=int")) << o;
    EXPECT_TRUE(has(o, "-DVH_CLASS_LUT=1")) << o;
    EXPECT_TRUE(has(o, "-DVH_LUT_OFFSET=32768")) << o;
    EXPECT_TRUE(has(o, "-DVH_TILE_W=8")) << o;
    EXPECT_TRUE(has(o, "-DVH_TILE_H=8")) << o;
    EXPECT_TRUE(has(o, "-DVH_SHARED_LOCAL=0")) << o;
    c.tile_width = 3;
    c.tile_height = 5;
    c.group_width = 4;
    c.double_accumulation = false;
    const std::string t = visibility_build_options(small_volume(VoxelType::Float32), Interpolation::Trilinear, c);
    EXPECT_TRUE(has(t, "-DVH_TILE_W=3") && has(t, "-DVH_TILE_H=5")) << t;
    EXPECT_TRUE(has(t, "-DVH_SHARED_LOCAL=1")) << t;
    EXPECT_TRUE(has(t, "-DVH_DOUBLE=0")) << t;
    EXPECT_TRUE(has(t, "-DVH_CLASS_LUT=0")) << t;
    EXPECT_TRUE(has(t, "-DVOXEL_T=float")) << t;
}

TEST(KernelConfig, VisibilityRangeCoversTheGridWithWholeGroupsOfTiles) {
    KernelConfig c;
    c.tile_width = 8;
    c.tile_height = 4;
    c.group_width = 2;
    c.group_height = 3;
    // 100 rays / 8 = 13 tiles -> 14 (whole groups of 2); 50 / 4 = 13 tiles -> 15 (groups of 3).
    const LaunchRange r = visibility_range(c, 100, 50, 7);
    EXPECT_EQ(r.dimensions, 3);
    EXPECT_EQ(r.global[0], 14u);
    EXPECT_EQ(r.global[1], 15u);
    EXPECT_EQ(r.global[2], 7u);
    EXPECT_EQ(r.local[0], 2u);
    EXPECT_EQ(r.local[1], 3u);
    EXPECT_EQ(r.local[2], 1u);
    const LaunchRange cpu = visibility_range(default_kernel_config("CPU"), 256, 256, 1);
    EXPECT_EQ(cpu.global[0], 32u);
    EXPECT_EQ(cpu.local[0], 1u);
}

TEST(KernelConfig, RunCacheTilesAndRange) {
    KernelConfig c;
    const std::string o = run_cache_build_options(small_volume(VoxelType::UInt8), Interpolation::Trilinear, c);
    EXPECT_TRUE(has(o, "-DVH_TILE_W=8") && has(o, "-DVH_TILE_H=8")) << o;
    EXPECT_TRUE(has(o, "-DVH_DOUBLE=1")) << o;
    c.run_tile = 4;
    const LaunchRange r = run_cache_range(c, 10, 9);
    EXPECT_EQ(r.dimensions, 2);
    EXPECT_EQ(r.global[0], 3u);
    EXPECT_EQ(r.global[1], 3u);
    EXPECT_EQ(r.local[0], 1u);
    EXPECT_EQ(r.local[1], 1u);
}

TEST(KernelConfig, PopulationLanesChunksAndRaysPerItem) {
    KernelConfig c;
    const std::string o = population_build_options(small_volume(VoxelType::UInt16), Interpolation::Trilinear, c);
    EXPECT_TRUE(has(o, "-DVH_LANES=8")) << o;
    EXPECT_TRUE(has(o, "-DVH_MAX_CHUNKS=16")) << o;
    EXPECT_TRUE(has(o, "-DVH_RAYS_PER_ITEM=256")) << o;
    EXPECT_EQ(population_range(c, 1000).global[0], 4u);   // ceil(1000 / 256)
    EXPECT_EQ(population_range(c, 1024).global[0], 4u);
    EXPECT_EQ(population_range(c, 1025).global[0], 5u);
    EXPECT_EQ(population_range(c, 1000).local[0], 1u);
    EXPECT_EQ(population_padded(c, 1), 8u);
    EXPECT_EQ(population_padded(c, 8), 8u);
    EXPECT_EQ(population_padded(c, 9), 16u);
    // 64 KiB budget, 32 bins: 65536 / 256 = 256 TFs fit, capped at 16 * 8 = 128.
    EXPECT_EQ(population_per_launch(c, 32, 65536), 128u);
    // 4096 bins: 2 fit, rounded down to 0 vectors, at least one vector of 8.
    EXPECT_EQ(population_per_launch(c, 4096, 65536), 8u);
    // 256 bins: 32 fit.
    EXPECT_EQ(population_per_launch(c, 256, 65536), 32u);
    c.population_lanes = 4;
    c.population_max_chunks = 2;
    EXPECT_EQ(population_per_launch(c, 32, 65536), 8u);
    EXPECT_TRUE(has(population_build_options(small_volume(VoxelType::UInt8), Interpolation::Nearest, c), "-DVH_LANES=4"));
}

TEST(KernelConfig, ImageKernelsRunOneRayPerItemInSquareGroups) {
    KernelConfig c;
    const LaunchRange r = image_range(c, 17, 8);
    EXPECT_EQ(r.dimensions, 2);
    EXPECT_EQ(r.global[0], 24u);
    EXPECT_EQ(r.global[1], 8u);
    EXPECT_EQ(r.local[0], 8u);
    EXPECT_EQ(r.local[1], 8u);
    c.image_group = 4;
    EXPECT_EQ(image_range(c, 17, 8).global[0], 20u);
    const std::string render = render_build_options(small_volume(VoxelType::UInt8), Interpolation::Trilinear, false);
    EXPECT_TRUE(has(render, "-DVH_TILE_W=1") && has(render, "-DVH_TILE_H=1") && has(render, "-DVH_DOUBLE=0")) << render;
    const std::string slices =
        slice_counts_build_options(small_volume(VoxelType::UInt8), Interpolation::Nearest, true, false);
    EXPECT_TRUE(has(slices, "-DVH_LOCAL_COUNTS=0") && has(slices, "-DVH_TILE_W=1")) << slices;
}

TEST(KernelConfig, WideVolumesIndexWithLong) {
    Volume v = small_volume(VoxelType::UInt8);
    v.dims = {2048, 1024, 1024};  // 2^31 voxels (the data is never touched)
    EXPECT_TRUE(has(sampling_build_options(v, Interpolation::Trilinear, true), "-DVH_INDEX_T=long"));
}

}  // namespace
TEST(KernelConfig, GradientSharesThePopulationSplitOfRays) {
    KernelConfig c;
    EXPECT_TRUE(has(gradient_build_options(c), "-DVH_RAYS_PER_ITEM=256")) << gradient_build_options(c);
    c.population_rays_per_item = 64;
    EXPECT_TRUE(has(gradient_build_options(c), "-DVH_RAYS_PER_ITEM=64")) << gradient_build_options(c);
    EXPECT_EQ(population_range(c, 1000).global[0], 16u);  // ceil(1000 / 64): the gradient's work-items
}

}  // namespace vh

// Launch chunks (KernelConfig::chunk_samples): every ray in exactly one chunk, whole views or whole work-group rows,
// chunk ranges with their global offsets; and VISHIST_KERNEL_CONFIG, which forces the CPU or GPU configuration.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "cl/kernel_config.hpp"
#include "core/error.hpp"

namespace vh {
namespace {

// How often each (view, row) is covered by the chunks.
std::vector<int> coverage(const std::vector<LaunchChunk>& chunks, std::size_t views, int height) {
    std::vector<int> n(views * static_cast<std::size_t>(height), 0);
    for (const LaunchChunk& c : chunks)
        for (std::size_t v = c.first_view; v < c.first_view + c.views; ++v)
            for (int b = c.first_row; b < c.first_row + c.rows; ++b) ++n.at(v * height + b);
    return n;
}

TEST(LaunchChunks, SmallViewsGoInWholeViewChunksOfAboutTheTarget) {
    KernelConfig c;
    c.chunk_samples = 1000;
    // 10 x 10 rays x 4 samples = 400 per view: two views per chunk, 7 views -> 4 chunks.
    const auto chunks = launch_chunks(c, 10, 10, 4, 7, 8);
    ASSERT_EQ(chunks.size(), 4u);
    EXPECT_EQ(chunks[0].first_view, 0u);
    EXPECT_EQ(chunks[0].views, 2u);
    EXPECT_EQ(chunks[3].first_view, 6u);
    EXPECT_EQ(chunks[3].views, 1u);
    for (const LaunchChunk& k : chunks) {
        EXPECT_EQ(k.first_row, 0);
        EXPECT_EQ(k.rows, 10);
    }
    EXPECT_EQ(coverage(chunks, 7, 10), std::vector<int>(70, 1));
    // A large target: everything in one launch, as before chunking.
    c.chunk_samples = std::uint64_t{1} << 40;
    EXPECT_EQ(launch_chunks(c, 10, 10, 4, 7, 8).size(), 1u);
}

TEST(LaunchChunks, LargeViewsSplitIntoWholeGranulesOfRows) {
    KernelConfig c;
    c.chunk_samples = 100 * 50 * 20;  // 20 rows of 100 rays x 50 samples
    // Granule 8: 16 rows per chunk; 100 rows -> 7 chunks per view, the last of 4 rows.
    const auto chunks = launch_chunks(c, 100, 100, 50, 3, 8);
    ASSERT_EQ(chunks.size(), 21u);
    for (const LaunchChunk& k : chunks) {
        EXPECT_EQ(k.views, 1u);
        EXPECT_EQ(k.first_row % 8, 0);
        EXPECT_TRUE(k.rows == 16 || k.first_row + k.rows == 100) << k.first_row << " " << k.rows;
    }
    EXPECT_EQ(coverage(chunks, 3, 100), std::vector<int>(300, 1));
    // A target below one granule still moves by whole granules.
    c.chunk_samples = 1;
    const auto tiny = launch_chunks(c, 100, 20, 50, 1, 8);
    ASSERT_EQ(tiny.size(), 3u);
    EXPECT_EQ(tiny[1].first_row, 8);
    EXPECT_EQ(tiny[2].rows, 4);
    EXPECT_TRUE(launch_chunks(c, 100, 20, 50, 0, 8).empty());
}

TEST(LaunchChunks, ChunkRangesOffsetByTilesAndViews) {
    KernelConfig c;
    c.tile_width = c.tile_height = 8;
    c.group_width = c.group_height = 1;
    EXPECT_EQ(visibility_row_granule(c), 8);
    // Rows 48..63 of view 2 of a 100 x 100 grid: work-items 6..7 along b.
    const LaunchRange r = visibility_chunk_range(c, 100, 100, {2, 1, 48, 16});
    EXPECT_EQ(r.offset, (std::array<std::size_t, 3>{0, 6, 2}));
    EXPECT_EQ(r.global, (std::array<std::size_t, 3>{13, 2, 1}));
    // The last chunk is padded to whole groups like a full launch; the kernel skips rows past the height.
    KernelConfig gpu = default_kernel_config("GPU");
    EXPECT_EQ(visibility_row_granule(gpu), 8);
    const LaunchRange last = visibility_chunk_range(gpu, 100, 100, {0, 3, 96, 4});
    EXPECT_EQ(last.offset, (std::array<std::size_t, 3>{0, 96, 0}));
    EXPECT_EQ(last.global, (std::array<std::size_t, 3>{104, 8, 3}));
    EXPECT_EQ(last.local, (std::array<std::size_t, 3>{8, 8, 1}));
    const LaunchRange image = image_chunk_range(gpu, 30, 50, {0, 1, 16, 16});
    EXPECT_EQ(image.offset, (std::array<std::size_t, 3>{0, 16, 0}));
    EXPECT_EQ(image.global, (std::array<std::size_t, 3>{32, 16, 1}));
    // A whole-view chunk has the full launch's range.
    EXPECT_EQ(visibility_chunk_range(gpu, 100, 100, {0, 5, 0, 100}).global, visibility_range(gpu, 100, 100, 5).global);
}

TEST(KernelConfigOverride, TheVariableForcesCpuOrGpuAndRejectsOtherValues) {
    ::unsetenv(kKernelConfigVariable);
    EXPECT_EQ(kernel_config_kind("CPU"), "CPU");
    EXPECT_EQ(device_kernel_config("CPU").tile_width, 8);
    ::setenv(kKernelConfigVariable, "gpu", 1);
    EXPECT_EQ(kernel_config_kind("CPU"), "GPU");
    const KernelConfig forced = device_kernel_config("CPU");
    EXPECT_EQ(forced.group_width, 8);
    EXPECT_EQ(forced.group_height, 8);
    EXPECT_EQ(forced.tile_width, 1);
    ::setenv(kKernelConfigVariable, "cpu", 1);
    EXPECT_EQ(device_kernel_config("GPU").group_width, 1);
    ::setenv(kKernelConfigVariable, "", 1);
    EXPECT_EQ(kernel_config_kind("GPU"), "GPU");
    ::setenv(kKernelConfigVariable, "fast", 1);
    try {
        kernel_config_kind("CPU");
        ADD_FAILURE() << "no error";
    } catch (const UsageError& e) {
        EXPECT_EQ(std::string(e.what()), "VISHIST_KERNEL_CONFIG is 'fast': expected cpu or gpu (or unset)");
    }
    ::unsetenv(kKernelConfigVariable);
}

}  // namespace
}  // namespace vh

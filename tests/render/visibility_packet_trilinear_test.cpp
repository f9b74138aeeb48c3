// The trilinear fast paths of kernels/visibility_packet.cl (kernels/vh_packet_trilinear.h) against visibility.cl's
// kernel, bit for bit: the row loads of the axis-z and axis-y marches (a step's row words from four 64-byte loads and
// two word permutes where each group of four lanes reads within one window, the gathers where not: wide ray spacing,
// lanes of a group in different rows, windows that would pass the volume's end) and the fetch-ahead of the oblique
// march (a step's voxel gathers one iteration before its lerps; the clamped words of cells at the volume's last
// voxels). Every voxel type (float32 keeps the gathers and the old oblique march: checked beside them).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/histogram_expect.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

// Seeded noise on a smooth ramp (bins change every few steps, as on cref.c's volume), as bytes; test::widened makes
// the other voxel types of the same scene.
Volume noisy_bytes(std::array<std::int64_t, 3> dims) {
    Volume v = test::constant_volume(dims, 0.0);
    std::uint32_t rng = 2024;
    for (std::int64_t z = 0, i = 0; z < dims[2]; ++z)
        for (std::int64_t y = 0; y < dims[1]; ++y)
            for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
                rng = rng * 1664525u + 1013904223u;
                const int value = static_cast<int>((3 * x + 5 * y + 7 * z) % 160) + static_cast<int>((rng >> 9) % 90);
                v.data[static_cast<std::size_t>(i)] = static_cast<std::byte>(value);
            }
    return v;
}

TfTable ramp_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    for (int i = 0; i < entries; ++i) tf.alpha.push_back(0.004 + 0.12 * i / entries);
    return tf;
}

// visibility.cl's kernel, or the packet kernel in the CPU configuration's shape (4 x 4) or another (width x 16 / width).
KernelConfig config(bool packet, int packet_width = 0) {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.packet_kernel = packet;
    if (packet_width) {
        c.packet_width = packet_width;
        c.packet_tile_width = 16;
        c.packet_tile_height = 4;
    }
    return c;
}

struct March {
    double step, ray_spacing;
};

void expect_like_scalar(const Volume& volume, const std::vector<View>& views, const std::vector<March>& marches,
                        const std::string& name, const TfTable& tf = ramp_tf(256), double ert = 0.0,
                        int packet_width = 0) {
    HistogramEngine scalar(test::runtime(), volume, config(false)),
        packet(test::runtime(), volume, config(true, packet_width));
    for (const March& m : marches) {
        HistogramSettings settings;
        settings.interpolation = Interpolation::Trilinear;
        settings.step = m.step;
        settings.ray_spacing = m.ray_spacing;
        settings.bins = 64;
        settings.tf_entries = tf.entries;
        settings.ert = ert;
        const std::string what = name + " step " + std::to_string(m.step) + " spacing " + std::to_string(m.ray_spacing);
        const auto a = scalar.compute(tf, settings, views), b = packet.compute(tf, settings, views);
        test::expect_every_view_sampled(a, what);
        test::expect_same_histograms(a, b, what);
    }
}

// Axis views along z and y, both directions, and with the image axes turned (yaw 90 with pitch +-90: a group's lanes
// in four rows, so the gathers).
const std::vector<View> kAxisViews = {{0, 0}, {180, 0}, {0, 90}, {0, -90}, {90, 90}, {90, -90}, {45, -90}};

TEST(PacketTrilinear, RowLoadsAlongZAndYEqualTheScalarKernel) {
    // Ray spacings whose groups of four lanes fit one window (0.45 to 2.9 voxels), fit it for bytes only (9.5: 28.5
    // voxels, beyond a 16-bit window) or never (23); steps inside cells, of one cell and across cells; even and odd
    // dims (lane 0 at even and odd voxels: the byte shift).
    const std::vector<March> marches = {{1.0, 1.0}, {0.6, 0.45}, {2.3, 2.9}, {1.0, 9.5}, {0.8, 23.0}};
    for (std::array<std::int64_t, 3> dims : {std::array<std::int64_t, 3>{70, 41, 37}, {71, 40, 36}})
        for (VoxelType type : test::kVoxelTypes)
            expect_like_scalar(test::widened(noisy_bytes(dims), type), kAxisViews, marches,
                               to_string(type) + " " + std::to_string(dims[0]));
}

TEST(PacketTrilinear, RowLoadsEqualTheScalarKernelForOtherPacketShapes) {
    // 16 x 1 and 8 x 2 packets: a group of four lanes is a quarter or a half of a packet row.
    for (int width : {16, 8})
        for (VoxelType type : {VoxelType::UInt8, VoxelType::UInt16})
            expect_like_scalar(test::widened(noisy_bytes({70, 41, 37}), type), kAxisViews, {{1.0, 1.0}, {0.6, 2.9}},
                               to_string(type) + " packet " + std::to_string(width), ramp_tf(256), 0.0, width);
}

TEST(PacketTrilinear, RowLoadsNearTheVolumesEndEqualTheScalarKernel) {
    // Small volumes: most windows would pass the volume's last voxel there, so packets fall back to the gathers; a
    // one-voxel x axis (the +x neighbour stride is 0).
    for (std::array<std::int64_t, 3> dims : {std::array<std::int64_t, 3>{33, 9, 8}, {21, 13, 11}, {1, 12, 10}})
        for (VoxelType type : test::kVoxelTypes)
            expect_like_scalar(test::widened(noisy_bytes(dims), type), kAxisViews, {{1.0, 1.0}, {0.7, 0.5}},
                               to_string(type) + " " + std::to_string(dims[0]) + "x" + std::to_string(dims[1]));
}

// Oblique views in every octant's direction, and one a little off an axis (long runs in one cell row).
const std::vector<View> kObliqueViews = {{37, 23}, {-61, 12}, {145, -40}, {200, 75}, {300, -8}, {3, 2}};

TEST(PacketTrilinear, FetchAheadEqualsTheScalarKernelObliquely) {
    const std::vector<March> marches = {{1.0, 1.0}, {0.5, 0.7}, {1.9, 2.2}};
    for (VoxelType type : test::kVoxelTypes) {
        expect_like_scalar(test::widened(noisy_bytes({45, 38, 31}), type), kObliqueViews, marches, to_string(type));
        // cells at the volume's last voxels (the words there are clamped and shifted) are a large share here
        expect_like_scalar(test::widened(noisy_bytes({9, 7, 6}), type), kObliqueViews, {{0.6, 0.4}},
                           to_string(type) + " small");
    }
}

TEST(PacketTrilinear, FetchAheadWithEarlyTerminationAndPerSliceTfsEqualsTheScalarKernel) {
    // Lanes stop compositing at different steps; a per-slice TF changes the TF row with the step (the step whose pair
    // is looked up is the one fetched the iteration before).
    const Volume volume = test::widened(noisy_bytes({40, 33, 29}), VoxelType::UInt16);
    TfTable strong = ramp_tf(256);
    for (double& a : strong.alpha) a = std::min(1.0, a * 6.0);
    expect_like_scalar(volume, kObliqueViews, {{1.0, 1.0}}, "ert", strong, 0.25);
    {
        HistogramSettings settings;
        settings.ert = 0.25;
        HistogramEngine packet(test::runtime(), volume, config(true));
        ASSERT_GT(packet.compute(strong, settings, kObliqueViews)[0].terminated_rays, 0u);  // the lanes do stop
    }
    TfTable depth;
    depth.entries = 256;
    depth.rows = 24;
    depth.row_kind = TfRows::PerSlice;
    for (int r = 0; r < depth.rows; ++r)
        for (int i = 0; i < 256; ++i) depth.alpha.push_back(strong.alpha[i] * (0.1 + 0.9 * r / depth.rows));
    expect_like_scalar(volume, kObliqueViews, {{1.0, 1.0}}, "per slice", depth);
}

}  // namespace
}  // namespace vh

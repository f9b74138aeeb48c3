// The axis packets of kernels/visibility_packet.cl (views straight along x, y or z, either direction: the cached
// planes/rows along z and y, the x-axis word cache, the scalar along-axis index of nearest sampling, the fused value
// table of byte voxels, the run log) against visibility.cl's kernel: the same histograms bit for bit for every voxel
// type, both interpolations, steps below and above one voxel, ray spacings above one, anisotropic spacing, value
// ranges that clip, odd dims (rays clipped at the box, lanes off the grid, rows that end at the volume's last voxel)
// and the packet shapes the CPU configuration and the tests use.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/histogram_expect.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

// Every axis view, both directions: +z, -z, +x, -x, -y (pitch 90), +y (pitch -90); one oblique view beside them.
const std::vector<View> kAxisViews = {{0, 0}, {180, 0}, {90, 0}, {270, 0}, {0, 90}, {0, -90}, {37, 23}};

// A smooth field plus seeded noise (so bins change every few steps, as in cref.c's volume) stored as `type`, with
// odd dims so the rays' clipped ranges differ across a packet and some packets have lanes off the grid.
Volume noisy_volume(std::array<std::int64_t, 3> dims, VoxelType type, std::array<double, 3> spacing = {1, 1, 1}) {
    Volume v = test::constant_volume(dims, 0.0, spacing);
    v.type = type;
    v.data.assign(static_cast<std::size_t>(v.voxel_count()) * voxel_size(type), std::byte{0});
    std::uint32_t rng = 12345;
    for (std::int64_t z = 0, i = 0; z < dims[2]; ++z)
        for (std::int64_t y = 0; y < dims[1]; ++y)
            for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
                rng = rng * 1664525u + 1013904223u;
                const double f = 0.5 + 0.3 * std::sin(0.21 * x + 0.1 * z) * std::cos(0.17 * y) +
                                 0.08 * ((rng >> 8) & 255) / 255.0;
                std::byte* at = v.data.data() + i * static_cast<std::int64_t>(voxel_size(type));
                if (type == VoxelType::UInt8) {
                    *at = static_cast<std::byte>(static_cast<std::uint8_t>(f * 255.0));
                } else if (type == VoxelType::UInt16) {
                    const auto u = static_cast<std::uint16_t>(f * 65535.0);
                    std::memcpy(at, &u, 2);
                } else if (type == VoxelType::Int16) {
                    const auto s = static_cast<std::int16_t>(f * 30000.0 - 15000.0);
                    std::memcpy(at, &s, 2);
                } else {
                    const auto g = static_cast<float>(f * 3.7 - 1.1);
                    std::memcpy(at, &g, 4);
                }
            }
    return v;
}

TfTable structured_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = 0.01 + 0.2 * std::exp(-std::pow((x - 0.6) / 0.1, 2));
    }
    return tf;
}

KernelConfig scalar_config() {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.packet_kernel = false;
    return c;
}

// The CPU configuration's packet kernel (4 x 4 packets, 8 x 8 tiles) or another packet shape.
KernelConfig packet_config(int width = 0, int tile_width = 0, int tile_height = 0) {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.packet_kernel = true;
    if (width) {
        c.packet_width = width;
        c.packet_tile_width = tile_width;
        c.packet_tile_height = tile_height;
    }
    return c;
}

void expect_same(const std::vector<ViewHistogram>& scalar, const std::vector<ViewHistogram>& packet,
                 const std::string& what) {
    test::expect_every_view_sampled(scalar, what);
    test::expect_same_histograms(scalar, packet, what);
}

struct March {
    double step = 1.0, ray_spacing = 1.0;
    int bins = 32, entries = 256;
    bool clip_range = false;
};

// Both kernels at every axis view, trilinear and nearest, with the march settings.
void expect_axis_views_like_scalar(const Volume& volume, const std::string& name, const March& m,
                                   const KernelConfig& packet = packet_config()) {
    HistogramEngine scalar(test::runtime(), volume, scalar_config()), vector(test::runtime(), volume, packet);
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        HistogramSettings settings;
        settings.step = m.step;
        settings.ray_spacing = m.ray_spacing;
        settings.interpolation = interpolation;
        settings.bins = m.bins;
        settings.tf_entries = m.entries;
        if (m.clip_range) {
            const auto [lo, hi] = volume.min_max();
            settings.range = std::pair{lo + 0.3 * (hi - lo), hi - 0.2 * (hi - lo)};
        }
        const TfTable tf = structured_tf(m.entries);
        expect_same(scalar.compute(tf, settings, kAxisViews), vector.compute(tf, settings, kAxisViews),
                    name + (interpolation == Interpolation::Nearest ? " nearest" : " trilinear") + " step " +
                        std::to_string(m.step) + " spacing " + std::to_string(m.ray_spacing));
    }
}

TEST(PacketAxisViews, EqualTheScalarKernelForEveryVoxelTypeAndDirection) {
    for (VoxelType type : test::kVoxelTypes)
        expect_axis_views_like_scalar(noisy_volume({29, 22, 17}, type), to_string(type), March{});
}

TEST(PacketAxisViews, EqualTheScalarKernelWithStepsInsideAndAcrossCells) {
    // step < 1: several samples per cell (the cached planes/rows/words are reused, nearest reuses the value class);
    // step > 1: cells are skipped (the caches are refilled); ray spacing > 1 and bins that do not divide the entries.
    for (VoxelType type : test::kVoxelTypes)
        for (March m : {March{0.37, 1.0, 32, 256}, March{2.6, 1.7, 48, 100}, March{0.5, 2.3, 256, 256}})
            expect_axis_views_like_scalar(noisy_volume({23, 18, 21}, type), to_string(type), m);
}

TEST(PacketAxisViews, EqualTheScalarKernelWithAnisotropicSpacingAndAClippedRange) {
    // Spacing makes the along-axis step a fraction of a voxel on one axis and more than one on another; the range
    // clamps values below and above it into the first and last entries.
    for (VoxelType type : test::kVoxelTypes) {
        March m;
        m.clip_range = true;
        m.ray_spacing = 1.3;
        expect_axis_views_like_scalar(noisy_volume({19, 26, 15}, type, {1.0, 0.6, 1.7}), to_string(type), m);
    }
}

TEST(PacketAxisViews, EqualTheScalarKernelForOtherPacketShapesAndThinVolumes) {
    // 16 x 1 and 8 x 2 packets (lanes spread along one image axis), and volumes with one-voxel axes (a zero +1
    // stride along the march or across it) and rows that end at the volume's last voxel (the word cache's fallback).
    for (VoxelType type : {VoxelType::UInt8, VoxelType::UInt16})
        for (KernelConfig shape : {packet_config(16, 16, 4), packet_config(8, 16, 4)})
            expect_axis_views_like_scalar(noisy_volume({21, 13, 11}, type), to_string(type) + " packet " +
                                                                              std::to_string(shape.packet_width),
                                          March{0.8, 1.0, 32, 256}, shape);
    for (std::array<std::int64_t, 3> dims : {std::array<std::int64_t, 3>{1, 9, 7}, {9, 1, 5}, {6, 5, 1}, {3, 2, 2}})
        for (VoxelType type : test::kVoxelTypes)
            expect_axis_views_like_scalar(noisy_volume(dims, type), to_string(type) + " " + std::to_string(dims[0]) +
                                                                        "x" + std::to_string(dims[1]) + "x" +
                                                                        std::to_string(dims[2]),
                                          March{0.7, 0.4, 32, 256});
}

TEST(PacketAxisViews, EqualTheScalarKernelWithEarlyTerminationAndTfRows) {
    // Early termination (lanes stop compositing at different steps) and per-slice TFs (no fused value table: the
    // TF row changes with the step) and per-view TFs (one fused table per view) on the axis views.
    const Volume volume = noisy_volume({25, 20, 18}, VoxelType::UInt8);
    HistogramEngine scalar(test::runtime(), volume, scalar_config()), vector(test::runtime(), volume, packet_config());
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        HistogramSettings settings;
        settings.interpolation = interpolation;
        TfTable strong = structured_tf(256);
        for (double& a : strong.alpha) a = std::min(1.0, a * 5.0);
        settings.ert = 0.3;
        const auto a = scalar.compute(strong, settings, kAxisViews), b = vector.compute(strong, settings, kAxisViews);
        ASSERT_GT(a[0].terminated_rays, 0u);
        expect_same(a, b, "ert");
        settings.ert = 0.0;
        TfTable depth;
        depth.entries = 256;
        depth.rows = 20;
        depth.row_kind = TfRows::PerSlice;
        for (int r = 0; r < depth.rows; ++r)
            for (int i = 0; i < 256; ++i) depth.alpha.push_back(strong.alpha[i] * (0.2 + 0.8 * r / depth.rows));
        expect_same(scalar.compute(depth, settings, kAxisViews), vector.compute(depth, settings, kAxisViews),
                    "per slice");
        TfTable per_view;
        per_view.entries = 256;
        per_view.rows = static_cast<int>(kAxisViews.size());
        per_view.row_kind = TfRows::PerView;
        for (int r = 0; r < per_view.rows; ++r)
            for (int i = 0; i < 256; ++i) per_view.alpha.push_back(strong.alpha[(i + 17 * r) % 256] / (r + 1));
        expect_same(scalar.compute(per_view, settings, kAxisViews), vector.compute(per_view, settings, kAxisViews),
                    "per view");
    }
}

}  // namespace
}  // namespace vh

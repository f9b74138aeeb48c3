// The nearest-sampling shortcuts of kernels/visibility_packet.cl against visibility.cl's kernel, bit for bit: the
// packet-row loads of axis packets along y and z (VH_NEAREST_ROWS: 4 x 4 packets one voxel apart along x read each
// row's four voxels with one load; rows that are not four consecutive voxels fall back to the gather), and the
// oblique packets' reads ahead (VH_NEAREST_AHEAD: voxels two steps and value classes one step ahead without the gate,
// voxels one step ahead with it), for every voxel type, 1D, per-slice and per-view TFs, early termination, the gate
// on and off, and rays whose packets have fewer steps than the reads ahead.
#include <array>
#include <cmath>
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

// Bytes from a seeded hash of the voxel index over a slow ramp (the bin changes at almost every step, as in cref.c's
// volume), widened to `type` (test::widened); a band of air (0) along z so that a TF with a clear first entry gives
// the gate clear bricks.
Volume hashed_volume(std::array<std::int64_t, 3> dims, VoxelType type) {
    Volume v = test::constant_volume(dims, 0.0);
    v.type = VoxelType::UInt8;
    v.data.assign(static_cast<std::size_t>(v.voxel_count()), std::byte{0});
    for (std::int64_t z = 0, i = 0; z < dims[2]; ++z)
        for (std::int64_t y = 0; y < dims[1]; ++y)
            for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
                std::uint32_t h = static_cast<std::uint32_t>(i) * 2654435761u;
                h ^= h >> 15;
                const int ramp = static_cast<int>(40 + 3 * x + 2 * y + z) % 200;
                const int value = z < dims[2] / 3 ? 0 : 1 + (ramp + static_cast<int>(h % 55)) % 255;
                v.data[static_cast<std::size_t>(i)] = static_cast<std::byte>(value);
            }
    return type == VoxelType::UInt8 ? v : test::widened(v, type);
}

KernelConfig scalar_config() {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.packet_kernel = false;
    c.count_cache = false;
    return c;
}

// The CPU configuration's packet kernel (4 x 4 packets), the gate forced on or off.
KernelConfig packet_config(bool gate) {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.packet_kernel = true;
    c.count_cache = false;  // every compute a first TF: the counting march
    c.packet_gate_min_clear = gate ? 0.0 : 2.0;
    return c;
}

// Entry 0 (the air band) clear, the rest a bump over a floor.
TfTable bump_tf(int entries, double floor) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = i == 0 ? 0.0 : floor + 0.25 * std::exp(-std::pow((x - 0.55) / 0.12, 2));
    }
    return tf;
}

TfTable per_slice_tf(const TfTable& tf, int rows) {
    TfTable out;
    out.entries = tf.entries;
    out.rows = rows;
    out.row_kind = TfRows::PerSlice;
    for (int r = 0; r < rows; ++r)
        for (double a : tf.alpha) out.alpha.push_back(a * (0.3 + 0.7 * r / rows));
    return out;
}

TfTable per_view_tf(const TfTable& tf, int rows) {
    TfTable out;
    out.entries = tf.entries;
    out.rows = rows;
    out.row_kind = TfRows::PerView;
    for (int r = 0; r < rows; ++r)
        for (int i = 0; i < tf.entries; ++i) out.alpha.push_back(tf.alpha[(i + 11 * r) % tf.entries] / (r + 1));
    return out;
}

struct Case {
    double step = 1.0, ray_spacing = 1.0, ert = 0.0;
    int bins = 32, entries = 256;
};

// visibility.cl's nearest march against the packet march with and without the gate, for a 1D, a per-slice and a
// per-view TF: counts, fixed-point sums, ray opacity and terminated rays equal at every view.
void expect_nearest_like_scalar(const Volume& volume, const std::vector<View>& views, const Case& c,
                                const std::string& what) {
    HistogramEngine scalar(test::runtime(), volume, scalar_config());
    HistogramEngine packet(test::runtime(), volume, packet_config(false));
    HistogramEngine gated(test::runtime(), volume, packet_config(true));
    HistogramSettings settings;
    settings.interpolation = Interpolation::Nearest;
    settings.step = c.step;
    settings.ray_spacing = c.ray_spacing;
    settings.ert = c.ert;
    settings.bins = c.bins;
    settings.tf_entries = c.entries;
    const TfTable tf = bump_tf(c.entries, c.ert > 0 ? 0.2 : 0.01);
    const std::vector<std::pair<std::string, TfTable>> tfs = {
        {"1D", tf}, {"per slice", per_slice_tf(tf, 23)}, {"per view", per_view_tf(tf, static_cast<int>(views.size()))}};
    for (const auto& [kind, table] : tfs) {
        const std::string name = what + " " + kind + " step " + std::to_string(c.step) + " spacing " +
                                 std::to_string(c.ray_spacing) + " ert " + std::to_string(c.ert);
        const auto expected = scalar.compute(table, settings, views);
        test::expect_every_view_sampled(expected, name);
        test::expect_same_histograms(expected, packet.compute(table, settings, views), name + " packet");
        test::expect_same_histograms(expected, gated.compute(table, settings, views), name + " gated");
        if (c.ert > 0) {
            std::uint64_t terminated = 0;
            for (const ViewHistogram& h : expected) terminated += h.terminated_rays;
            EXPECT_GT(terminated, 0u) << name;
        }
    }
}

// +z, -z, -y, +y (the row loads where the image's first axis runs along +x; -z runs along -x: the gather) and +x.
const std::vector<View> kAxisViews = {{0, 0}, {180, 0}, {0, 90}, {0, -90}, {90, 0}};

TEST(PacketNearest, RowLoadsEqualTheScalarKernelAtAxisViews) {
    // dims.x 37: the last packets of each row of rays reach past the volume's x edge (clamped lanes: not four
    // consecutive voxels, so the gather); ray spacing 1 (rows of four consecutive voxels), 0.5 (two lanes per
    // voxel) and 1.5 (gaps): the two last read by gathers.
    for (VoxelType type : test::kVoxelTypes)
        for (Case c :
             {Case{1.0, 1.0}, Case{0.7, 1.0, 0.0, 48, 100}, Case{1.0, 0.5}, Case{2.2, 1.5}, Case{1.0, 1.0, 0.4}})
            expect_nearest_like_scalar(hashed_volume({37, 26, 30}, type), kAxisViews, c, to_string(type) + " axis");
}

TEST(PacketNearest, RowLoadsEqualTheScalarKernelWhereRowsEndAtTheVolumesLastVoxel) {
    // dims.x a multiple of 4 (every packet row inside, the last one ending at the row's last voxel; the very last
    // load ends at the volume's last voxel) and a volume four voxels wide (one packet across).
    for (VoxelType type : test::kVoxelTypes)
        for (std::array<std::int64_t, 3> dims : {std::array<std::int64_t, 3>{32, 16, 12}, {4, 9, 7}, {8, 4, 4}})
            expect_nearest_like_scalar(hashed_volume(dims, type), kAxisViews, Case{},
                                       to_string(type) + " " + std::to_string(dims[0]) + "x" +
                                           std::to_string(dims[1]) + "x" + std::to_string(dims[2]));
}

TEST(PacketNearest, ReadsAheadEqualTheScalarKernelAtObliqueViews) {
    // Oblique views (the reads ahead); steps below one voxel (a voxel read for several steps), above it (voxels
    // skipped) and early termination.
    const std::vector<View> views = {{37, 23}, {120, -50}, {200, 10}, {300, 70}};
    for (VoxelType type : test::kVoxelTypes)
        for (Case c : {Case{1.0, 1.0}, Case{0.37, 1.3, 0.0, 48, 100}, Case{2.6, 0.8}, Case{0.8, 1.0, 0.3}})
            expect_nearest_like_scalar(hashed_volume({31, 27, 24}, type), views, c, to_string(type) + " oblique");
}

TEST(PacketNearest, ReadsAheadEqualTheScalarKernelWherePacketsHaveOneOrTwoSteps) {
    // Thin volumes and long steps: packets whose range is one or two steps (the reads ahead run past the last step:
    // clamped positions, values unused) and one-voxel axes.
    const std::vector<View> views = {{37, 23}, {120, -50}, {250, 35}};
    for (VoxelType type : test::kVoxelTypes)
        for (std::array<std::int64_t, 3> dims : {std::array<std::int64_t, 3>{20, 18, 2}, {1, 15, 13}, {12, 1, 9}})
            for (double step : {1.0, 4.0})
                expect_nearest_like_scalar(hashed_volume(dims, type), views, Case{step, 1.0},
                                           to_string(type) + " thin " + std::to_string(dims[0]) + "x" +
                                               std::to_string(dims[1]) + "x" + std::to_string(dims[2]));
}

}  // namespace
}  // namespace vh

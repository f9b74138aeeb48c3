// The gate of kernels/visibility_packet.cl's full march (VH_GATE: a step where no lane can change the sums, each lane
// in a brick clear for the TF or with final sums, takes no TF pair and composites nothing) against visibility.cl's
// full march and the packet march without the gate: the same counts, fixed-point sums, ray opacity and terminated
// rays bit for bit (and, with VH_GATE_COUNT, steps where every lane is in such a brick of one bin counted without
// reading the volume), with TFs where the gate fires on most steps and where it never does, volumes built so that a
// packet straddles clear and non-clear bricks and so that every lane's sums become final inside a brick (T = 0, T < ert,
// the ert = 0 stop rule), axis and oblique views, both interpolations, per-slice and per-view TFs, every dataset.
#include <algorithm>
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

// Axis views both ways along z, x and y, and oblique ones.
const std::vector<View> kViews = {{0, 0}, {180, 0}, {90, 0}, {270, 0}, {0, 90}, {0, -90}, {37, 23}, {120, -50}};

KernelConfig base_config() {
    KernelConfig c = default_kernel_config(test::runtime().info().type);
    c.count_cache = false;  // every compute is a first TF: the counting march
    return c;
}
KernelConfig scalar_config() {
    KernelConfig c = base_config();
    c.packet_kernel = false;
    return c;
}
KernelConfig packet_config(bool gate, int width = 4) {
    KernelConfig c = base_config();
    c.packet_kernel = true;
    c.packet_width = width;
    c.packet_tile_width = width == 16 ? 16 : 8;
    c.packet_tile_height = width == 16 ? 4 : 8;
    c.packet_gate_min_clear = gate ? 0.0 : 2.0;
    return c;
}

void expect_same(const std::vector<ViewHistogram>& expected, const std::vector<ViewHistogram>& actual,
                 const std::string& what) {
    test::expect_every_view_sampled(expected, what);
    test::expect_same_histograms(expected, actual, what);
}

// Bone/soft tissue as bench_adaptive's: 0 below `air`, a soft bump, an opaque-ish bone ramp (the gate fires in air).
TfTable ct_tf(int entries, double air) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        const double soft = 0.05 * std::exp(-std::pow((x - (air + 0.08)) / 0.04, 2));
        const double bone = x > air + 0.2 ? std::min(0.6, (x - air - 0.2) * 3.0) : 0.0;
        tf.alpha[i] = x < air ? 0.0 : std::min(1.0, soft + bone);
    }
    return tf;
}

// Opacity > 0 but for the lowest entry (so the host makes the class codes and runs the gate), never close to 1: on a
// volume whose bricks each span several entries no brick is clear and T stays far from 0 (the gate never fires).
TfTable faint_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) tf.alpha[i] = 0.004 + 0.02 * (i + 0.5) / entries;
    tf.alpha[0] = 0.0;
    return tf;
}

// Opacity 0 below x0, `top` from x1 up, a ramp between.
TfTable step_tf(int entries, double x0, double x1, double top) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = x < x0 ? 0.0 : x >= x1 ? top : top * (x - x0) / (x1 - x0);
    }
    return tf;
}

// Statistics of the gated march beside visibility.cl's: samples composited by each (the gate leaves out those of lanes
// whose sums are final), samples read by the gated march (the gate counts some without reading them) and in all.
struct GateStats {
    std::uint64_t gated_composited = 0, scalar_composited = 0, gated_sampled = 0, samples = 0;
};

// The three marches on `volume` with `tf` at the views, trilinear and nearest, ert 0 and `ert`: the gated packet march
// equals visibility.cl's full march and the packet march without the gate.
GateStats expect_gate_like_full(const Volume& volume, const TfTable& tf, const std::string& name, double ert = 0.05,
                                const std::vector<View>& views = kViews, double step = 1.0, int width = 4) {
    HistogramEngine scalar(test::runtime(), volume, scalar_config());
    HistogramEngine plain(test::runtime(), volume, packet_config(false, width));
    HistogramEngine gated(test::runtime(), volume, packet_config(true, width));
    GateStats stats;
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest})
        for (double e : {0.0, ert}) {
            HistogramSettings settings;
            settings.interpolation = interpolation;
            settings.tf_entries = tf.entries;
            settings.ert = e;
            settings.step = step;
            const std::string what = name + (interpolation == Interpolation::Nearest ? " nearest" : " trilinear") +
                                     " ert " + std::to_string(e);
            const auto reference = scalar.compute(tf, settings, views);
            stats.scalar_composited += scalar.last_timing().samples_composited;
            expect_same(reference, plain.compute(tf, settings, views), what + " (packet, no gate)");
            expect_same(reference, gated.compute(tf, settings, views), what + " (packet, gate)");
            stats.gated_composited += gated.last_timing().samples_composited;
            stats.gated_sampled += gated.last_timing().samples_sampled;
            stats.samples += gated.last_timing().samples;
            EXPECT_EQ(gated.last_timing().samples, scalar.last_timing().samples) << what;
            EXPECT_EQ(plain.last_timing().samples_sampled, plain.last_timing().samples) << what;
        }
    return stats;
}

// A byte volume of `dims`: value `clear_value` where clear(x, y, z), else a smooth field with seeded noise (so bins
// change every few steps).
template <class Clear>
Volume split_volume(std::array<std::int64_t, 3> dims, Clear clear, int clear_value = 12) {
    Volume v = test::constant_volume(dims, 0.0);
    std::uint32_t rng = 777;
    for (std::int64_t z = 0, i = 0; z < dims[2]; ++z)
        for (std::int64_t y = 0; y < dims[1]; ++y)
            for (std::int64_t x = 0; x < dims[0]; ++x, ++i) {
                rng = rng * 1664525u + 1013904223u;
                const double f = 0.62 + 0.22 * std::sin(0.3 * x + 0.2 * z) * std::cos(0.23 * y) +
                                 0.12 * ((rng >> 8) & 255) / 255.0;
                const int value = clear(x, y, z) ? clear_value : static_cast<int>(std::clamp(f, 0.0, 1.0) * 255.0);
                v.data[static_cast<std::size_t>(i)] = static_cast<std::byte>(value);
            }
    return v;
}

TEST(PacketGate, EqualsTheFullMarchWhereAPacketStraddlesClearAndOpaqueBricks) {
    // Clear where x + 2y < 40 (an oblique boundary: the packets along it have lanes in clear bricks and lanes in
    // bricks that are not), noise elsewhere; the TF is 0 below 0.3 (the clear value 12 is 0.05).
    const Volume bytes = split_volume({45, 37, 31}, [](auto x, auto y, auto) { return x + 2 * y < 40; });
    const TfTable tf = step_tf(256, 0.3, 0.7, 0.15);
    for (VoxelType type : {VoxelType::UInt8, VoxelType::UInt16, VoxelType::Int16, VoxelType::Float32}) {
        const GateStats s = expect_gate_like_full(type == VoxelType::UInt8 ? bytes : test::widened(bytes, type), tf,
                                                  "straddle type " + std::to_string(static_cast<int>(type)));
        // The packets wholly inside the clear part (one bin there) were counted without reading their samples.
        EXPECT_LT(s.gated_sampled, s.samples) << static_cast<int>(type);  // measured 94 %
    }
    // Steps below and above one voxel; 16 x 1 packets.
    expect_gate_like_full(bytes, tf, "straddle step 0.6", 0.05, kViews, 0.6);
    expect_gate_like_full(bytes, tf, "straddle step 2.3", 0.05, kViews, 2.3);
    expect_gate_like_full(bytes, tf, "straddle 16x1", 0.05, kViews, 1.0, 16);
}

TEST(PacketGate, EqualsTheFullMarchWhereEveryLanesSumsBecomeFinalInsideABrick) {
    // A slab across the whole volume at z = 9 .. 17 (its ends inside bricks: bricks are 8 cells) of value 255, noise
    // on both sides, no clear voxel. TF: opacity 1 at 255 (T = 0 exactly: keep 0), 0.999 (T under 2^-50 in six
    // samples: the ert = 0 stop rule) or 0.9 (T < 0.05 for ert = 0.05 in two samples); faint elsewhere. Behind the
    // slab every lane's sums are final while its bricks are not clear: only the gate's `done` lanes make those steps
    // quiet.
    const Volume bytes = split_volume({29, 27, 40}, [](auto, auto, auto z) { return z >= 9 && z <= 17; }, 255);
    for (double top : {1.0, 0.999, 0.9}) {
        TfTable tf = faint_tf(256);
        for (int i = 250; i < 256; ++i) tf.alpha[i] = top;
        const GateStats s =
            expect_gate_like_full(bytes, tf, "slab " + std::to_string(top), 0.05, {{0, 0}, {180, 0}, {20, 10}});
        // At ert = 0 the lanes behind the slab (opacity > 0 there, T > 0) are no longer composited: the stop rule
        // fired (with T = 0, or T < ert, neither march counts those samples as composited).
        if (top == 0.999) EXPECT_LT(s.gated_composited, s.scalar_composited) << top;
    }
    // Slow decay: 0.5 in a slab 60 voxels thick, so T crosses 1 / (4 fixed_scale) a factor 2 per sample and the
    // open run's fixed-point value is still moving there (the stop rule's check of it decides).
    const Volume thick = split_volume({29, 27, 80}, [](auto, auto, auto z) { return z >= 9 && z <= 70; }, 255);
    TfTable half = faint_tf(256);
    for (int i = 250; i < 256; ++i) half.alpha[i] = 0.5;
    const GateStats s = expect_gate_like_full(thick, half, "thick slab", 0.05, {{0, 0}, {180, 0}});
    EXPECT_LT(s.gated_composited, s.scalar_composited);
}

TEST(PacketGate, CountsARayThatStopsRightBeforeAClearBrickAsTerminated) {
    // Clear (value 12, opacity 0) but for an opaque layer at z = 13 .. 15; the samples from z = 16 on lie in clear
    // bricks (bricks of 8 cells). Along +z a ray's T falls below ert = 0.2 in the layer, so the full march terminates
    // it at the next sample, in a clear brick, where the gated march's step is quiet: the stop test still runs there.
    Volume layer = test::constant_volume({29, 27, 40}, 12.0);
    for (std::int64_t z = 13; z <= 15; ++z)
        for (std::int64_t i = 0; i < 29 * 27; ++i) layer.data[static_cast<std::size_t>(z * 29 * 27 + i)] = std::byte{255};
    layer.data[0] = std::byte{0};  // a value range 0 .. 255
    const TfTable tf = step_tf(256, 0.3, 0.5, 0.9);
    HistogramEngine scalar(test::runtime(), layer, scalar_config());
    HistogramSettings settings;
    settings.ert = 0.2;
    ASSERT_GT(scalar.compute(tf, settings, {{0, 0}})[0].terminated_rays, 0u);
    expect_gate_like_full(layer, tf, "stop before clear", 0.2, {{0, 0}, {180, 0}, {20, 10}});
}

TEST(PacketGate, EqualsTheFullMarchWithOpaqueVoxelsBesideBrickFaces) {
    // Clear (value 12) but for lines of voxels along each axis where the other two coordinates are 7 mod 16 (the last
    // voxel of a brick before a face: the brick past the face holds no such voxel and is clear): a sample whose cell or
    // voxel is assigned to the wrong brick takes a clear brick's code beside an opaque voxel.
    const auto near_face = [](std::int64_t c) { return c % 16 == 7; };
    const Volume bytes = split_volume({45, 41, 37}, [&](auto x, auto y, auto z) {
        return !((near_face(x) && near_face(y)) || (near_face(y) && near_face(z)) || (near_face(x) && near_face(z)));
    });
    // Opacity from just above the clear value (12 of 0 .. 255): a sample that interpolates an opaque voxel at all has
    // opacity > 0.
    const TfTable tf = step_tf(256, 0.06, 0.2, 0.8);
    for (VoxelType type : {VoxelType::UInt8, VoxelType::Int16})
        expect_gate_like_full(type == VoxelType::UInt8 ? bytes : test::widened(bytes, type), tf,
                              "face voxels type " + std::to_string(static_cast<int>(type)));
    expect_gate_like_full(bytes, tf, "face voxels 16x1", 0.05, kViews, 1.0, 16);
}

TEST(PacketGate, EqualsTheFullMarchWhenItNeverFiresAndWithTfRows) {
    const Volume bytes = split_volume({45, 37, 31}, [](auto x, auto y, auto) { return x + 2 * y < 40; });
    // Noise everywhere (no clear region): no brick is clear, no sums become final, every sample is read.
    const Volume noise = split_volume({45, 37, 31}, [](auto, auto, auto) { return false; });
    const GateStats faint = expect_gate_like_full(noise, faint_tf(256), "faint");
    EXPECT_EQ(faint.gated_sampled, faint.samples);
    EXPECT_EQ(faint.gated_composited, faint.scalar_composited);
    expect_gate_like_full(bytes, faint_tf(256), "faint, clear region");
    // Per slice: clear below 0.3 in every row (the union row), the opacity growing with depth; per view: one row
    // clear nearly everywhere, one never clear, one opaque.
    const ViewGeometry g = make_view_geometry(bytes, {0, 0}, 1.0, 1.0);
    const TfTable base = step_tf(256, 0.3, 0.7, 0.4);
    TfTable depth;
    depth.entries = 256;
    depth.rows = g.samples_per_ray / 2;
    depth.row_kind = TfRows::PerSlice;
    for (int r = 0; r < depth.rows; ++r)
        for (int i = 0; i < 256; ++i) depth.alpha.push_back(base.alpha[i] * (0.2 + 0.8 * r / depth.rows));
    expect_gate_like_full(bytes, depth, "per slice");
    TfTable per_view;
    per_view.entries = 256;
    per_view.rows = 3;
    per_view.row_kind = TfRows::PerView;
    const TfTable rows[3] = {step_tf(256, 0.9, 0.95, 0.3), faint_tf(256), step_tf(256, 0.3, 0.35, 1.0)};
    for (const TfTable& row : rows) per_view.alpha.insert(per_view.alpha.end(), row.alpha.begin(), row.alpha.end());
    expect_gate_like_full(bytes, per_view, "per view", 0.05, {{0, 0}, {37, 23}, {90, 0}, {120, -50}});
}

TEST(DatasetsPacketGate, EqualsTheFullMarchOnEveryDataset) {
    VISHIST_REQUIRE_DATASETS();
    struct Case {
        const char* path;
        double air;
    };
    for (const Case& c : {Case{"cthead/CThead.nhdr", 0.25}, Case{"lidc2_chest_ct/LIDC2.nhdr", 0.35},
                          Case{"engine/engine.nhdr", 0.2}, Case{"mri_colin27/ch2.nhdr", 0.2},
                          Case{"neghip/neghip.nhdr", 0.2}, Case{"headsq_quarter_mri/headsq_quarter.nhdr", 0.2}}) {
        const Volume& volume = test::cached_volume(c.path);
        expect_gate_like_full(volume, ct_tf(256, c.air), std::string(c.path) + " ct tf", 0.05,
                              {{0, 0}, {90, 0}, {0, -90}, {37, 23}});
        expect_gate_like_full(volume, faint_tf(256), std::string(c.path) + " faint tf", 0.05, {{180, 0}, {200, -65}});
    }
}

}  // namespace
}  // namespace vh

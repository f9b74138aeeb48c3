// The slab march over each slab buffer's brick grid (--march adaptive, render/slab_visibility.hpp) against the full
// slab march and the single-volume full march: carried bit for bit equal to both, two passes bit for bit equal to
// the full two passes, for slab counts 1, 2, 3 and nz, views along +z, -z, x, -y and oblique, trilinear and nearest,
// ert 0 and > 0, 1D, per-slice and per-view TFs with and without clear entries, uint8 / int16 / float voxels, on a
// synthetic volume whose bricks straddle the slab boundaries, the shipped volumes and (Datasets*) the shared ones.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "render/slab_visibility.hpp"
#include "render/view_geometry.hpp"
#include "support/cl_fixture.hpp"
#include "support/histogram_expect.hpp"
#include "support/test_support.hpp"
#include "support/tf_cases.hpp"

namespace vh {
namespace {

// +z, -z, +x (no z step: each ray in one slab), -y (pitch 90), two oblique (one crossing the slabs upward, one down).
const std::vector<View> kViews = {{0, 0}, {180, 0}, {90, 0}, {0, 90}, {33, -61}, {217, 47}};

// 37 x 30 x 45 uint8: air (0) around a noisy ball (100..131), a plate of 220 over z 13..22 crossing it, a uniform
// block of 60 over z 27..40 and seeded noise in one corner. The slab bounds of K = 2, 3 (22; 15, 30) and every
// layer of K = nz are off the brick faces (multiples of 8) of the whole volume's grid, so its bricks straddle them.
Volume synthetic_volume() {
    Volume v = test::constant_volume({37, 30, 45}, 0.0);
    v.path = "<synthetic slabs>";
    std::uint32_t seed = 2024;
    for (std::int64_t z = 0; z < 45; ++z)
        for (std::int64_t y = 0; y < 30; ++y)
            for (std::int64_t x = 0; x < 37; ++x) {
                seed = seed * 1664525u + 1013904223u;
                const double dx = x - 17.5, dy = y - 14.0, dz = z - 20.0;
                int value = 0;
                if (dx * dx + dy * dy + dz * dz < 11.0 * 11.0) value = 100 + static_cast<int>(seed >> 27);
                if (z >= 13 && z <= 22 && x >= 4 && x < 30 && y >= 6 && y < 26) value = 220;
                if (z >= 27 && z <= 40 && x >= 20 && y < 18) value = 60;
                if (x < 8 && y >= 22 && z < 12) value = static_cast<int>(seed >> 24);
                v.data.data()[x + 37 * (y + 30 * z)] = static_cast<std::byte>(value);
            }
    v.data.data()[v.data.size() - 1] = std::byte{255};  // the value range 0..255
    return v;
}

// The same voxels as float (exact: small integers).
Volume as_float(const Volume& bytes) {
    Volume out = bytes;
    out.type = VoxelType::Float32;
    out.data.assign(static_cast<std::size_t>(bytes.voxel_count()) * 4, std::byte{0});
    for (std::int64_t i = 0; i < bytes.voxel_count(); ++i) {
        const float f = static_cast<float>(std::to_integer<int>(bytes.data[static_cast<std::size_t>(i)])) * 0.5f - 3.0f;
        std::memcpy(out.data.data() + 4 * i, &f, 4);
    }
    return out;
}

struct Tfs {
    std::vector<std::pair<std::string, TfTable>> list;
};

// Air clear (a first TF of a CT), the same 40x more opaque (rays stop at T = 0 and are counted by brick), a ramp
// with no clear entry, per-slice and per-view tables of the first.
Tfs tf_cases(const Volume& volume, const HistogramSettings& settings) {
    const ViewGeometry g = make_view_geometry(volume, kViews.front(), settings.step, settings.ray_spacing);
    const TfTable air = test::air_clear_tf(settings.tf_entries, 0.2);
    TfTable ramp;
    ramp.entries = settings.tf_entries;
    for (int i = 0; i < ramp.entries; ++i) ramp.alpha.push_back(0.002 + 0.05 * i / ramp.entries);
    return {{{"air-clear", air},
             {"opaque", test::air_clear_tf(settings.tf_entries, 0.2, 40.0)},
             {"no-clear-entry", ramp},
             {"per-slice", test::per_slice_tf(air, g.samples_per_ray / 3)},
             {"per-view", test::per_view_tf(air, 3)}}};
}

KernelConfig slab_config(bool adaptive, bool double_accumulation = true) {
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.adaptive_march = adaptive;
    config.double_accumulation = double_accumulation;
    return config;
}

// The single-volume full march (every sample read: no gate, no count cache).
std::vector<ViewHistogram> single_volume(const Volume& volume, const TfTable& tf, const HistogramSettings& settings,
                                         bool double_accumulation) {
    KernelConfig config = slab_config(false, double_accumulation);
    config.count_cache = false;
    config.packet_gate_min_clear = 2.0;
    HistogramEngine engine(test::runtime(), volume, config);
    return engine.compute(tf, settings, kViews);
}

struct Totals {
    std::uint64_t samples = 0, sampled = 0;
};

// For one TF and settings: adaptive carried == full carried == single volume, adaptive two passes == full two
// passes (and counts == single volume), bit for bit, for each slab count; ert > 0 within the bound of ert = 0.
// Adds the adaptive carried march's samples and reads to `totals`.
void expect_slab_marches_agree(const Volume& volume, const TfTable& tf, const HistogramSettings& settings,
                               const std::vector<int>& slab_counts, bool two_passes, const std::string& what,
                               Totals& totals, bool double_accumulation = true) {
    const std::vector<ViewHistogram> whole = single_volume(volume, tf, settings, double_accumulation);
    test::expect_every_view_sampled(whole, what);
    std::vector<ViewHistogram> exact;
    if (settings.ert > 0.0) {
        HistogramSettings no_ert = settings;
        no_ert.ert = 0.0;
        exact = single_volume(volume, tf, no_ert, double_accumulation);
    }
    for (int k : slab_counts) {
        const std::string at = what + ", K = " + std::to_string(k);
        const SlabRun adaptive = compute_in_slabs(test::runtime(), volume, slab_config(true, double_accumulation), tf,
                                                  settings, kViews, k, SlabMode::Carry);
        const SlabRun full = compute_in_slabs(test::runtime(), volume, slab_config(false, double_accumulation), tf,
                                              settings, kViews, k, SlabMode::Carry);
        test::expect_same_histograms(full.views, adaptive.views, at + " carried: adaptive vs full slab march");
        test::expect_same_histograms(whole, adaptive.views, at + " carried: adaptive slabs vs single volume");
        EXPECT_EQ(full.samples_sampled, full.samples) << at;  // the full march reads every sample
        EXPECT_EQ(adaptive.samples, full.samples) << at;
        EXPECT_LE(adaptive.samples_sampled, adaptive.samples) << at;
        EXPECT_EQ(adaptive.samples_composited, full.samples_composited) << at;
        totals.samples += adaptive.samples;
        totals.sampled += adaptive.samples_sampled;
        for (std::size_t v = 0; v < exact.size(); ++v) {  // ert > 0: counts exact, sums within the reported bound
            EXPECT_EQ(adaptive.views[v].count, exact[v].count) << at << ", view " << v;
            double dropped = 0.0;
            for (std::size_t b = 0; b < exact[v].visibility_sum.size(); ++b) {
                EXPECT_LE(adaptive.views[v].visibility_sum[b], exact[v].visibility_sum[b] + 1e-12) << at;
                dropped += exact[v].visibility_sum[b] - adaptive.views[v].visibility_sum[b];
            }
            EXPECT_LE(dropped, adaptive.views[v].ert_bound + 1e-9) << at << ", view " << v;
        }
        if (!two_passes) continue;
        const SlabRun adaptive_two = compute_in_slabs(test::runtime(), volume, slab_config(true, double_accumulation),
                                                      tf, settings, kViews, k, SlabMode::TwoPass);
        const SlabRun full_two = compute_in_slabs(test::runtime(), volume, slab_config(false, double_accumulation), tf,
                                                  settings, kViews, k, SlabMode::TwoPass);
        test::expect_same_histograms(full_two.views, adaptive_two.views, at + " two passes: adaptive vs full");
        for (std::size_t v = 0; v < kViews.size(); ++v)
            EXPECT_EQ(adaptive_two.views[v].count, whole[v].count) << at << " two passes, view " << v;
        EXPECT_LE(adaptive_two.samples_sampled, full_two.samples_sampled) << at;
    }
}

std::vector<int> all_counts(const Volume& volume) { return {1, 2, 3, static_cast<int>(volume.dims[2])}; }

TEST(SlabAdaptive, EqualsTheFullSlabMarchAndTheSingleVolumeOnASyntheticVolume) {
    const Volume bytes = synthetic_volume();
    const std::vector<std::pair<std::string, Volume>> volumes = {
        {"uint8", bytes}, {"int16", test::widened(bytes, VoxelType::Int16)}, {"float", as_float(bytes)}};
    Totals air;
    for (const auto& [type, volume] : volumes)
        for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest})
            for (double ert : {0.0, 0.05}) {
                HistogramSettings settings;
                settings.bins = 24;
                settings.step = 0.8;
                settings.ray_spacing = 1.5;
                settings.interpolation = interpolation;
                settings.ert = ert;
                for (const auto& [name, tf] : tf_cases(volume, settings).list) {
                    // every slab count for the 1D TFs at ert 0; 1, 2, 3 for the rest
                    const bool every = ert == 0.0 && tf.rows == 1 && name != "no-clear-entry";
                    const std::vector<int> counts = every ? all_counts(volume) : std::vector<int>{1, 2, 3};
                    Totals t;
                    expect_slab_marches_agree(volume, tf, settings, counts, true,
                                              type + " " + to_string(interpolation) + " ert " + std::to_string(ert) +
                                                  " tf " + name,
                                              name == "air-clear" ? air : t);
                }
            }
    // The brick grid saved reads: the air-clear TF's samples in single-bin air bricks were counted by brick (measured
    // 61 % read: a small volume, most of its bricks meet the objects).
    EXPECT_LT(air.sampled, air.samples * 7 / 10) << air.sampled << " of " << air.samples;
}

TEST(SlabAdaptive, FloatAccumulationEqualsTheFullSlabMarchAndTheSingleVolume) {
    const Volume volume = synthetic_volume();
    Totals totals;
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        HistogramSettings settings;
        settings.bins = 24;
        settings.ray_spacing = 1.5;
        settings.interpolation = interpolation;
        for (const auto& [name, tf] : tf_cases(volume, settings).list)
            expect_slab_marches_agree(volume, tf, settings, {2, 3}, true,
                                      "float accumulation " + to_string(interpolation) + " tf " + name, totals, false);
    }
}

// A run that stays open across slab boundaries through bricks counted without sampling: an opaque shell (250, 3
// voxels thick) round one uniform value (90: one bin, opacity > 0). Behind the shell T = 0, every brick inside is
// counted, and the run of the inner value grows across the slabs (K = 2, 5, 7, nz) and ends at the far shell, as
// in the full march.
TEST(SlabAdaptive, AnOpenRunCarriesAcrossSlabsThroughCountedBricks) {
    Volume volume = test::constant_volume({40, 40, 70}, 90.0);
    volume.path = "<opaque shell>";
    for (std::int64_t z = 0; z < 70; ++z)
        for (std::int64_t y = 0; y < 40; ++y)
            for (std::int64_t x = 0; x < 40; ++x)
                if (std::min({x, y, z, 39 - x, 39 - y, 69 - z}) < 3) volume.data.data()[x + 40 * (y + 40 * z)] = std::byte{250};
    volume.data.data()[0] = std::byte{0};  // the value range 0..250
    TfTable tf = test::air_clear_tf(256, 0.1, 40.0);
    HistogramSettings settings;
    settings.bins = 16;
    settings.ray_spacing = 1.0;
    Totals totals;
    expect_slab_marches_agree(volume, tf, settings, {2, 5, 7, 70}, true, "opaque shell", totals);
    // Rays through the shell's bricks read them all; the 3 x 3 x 7 inner bricks of the others are counted (measured
    // 69 %: the shell's bricks are 2 of 5 along x and y).
    EXPECT_LT(totals.sampled, totals.samples * 4 / 5) << totals.sampled << " of " << totals.samples;
}

TEST(SlabAdaptive, ShippedVolumes) {
    Totals totals;
    for (const char* path : {"data/neghip.nhdr", "data/headsq_quarter.nhdr", "data/engine_crop.nhdr"}) {
        const Volume& volume = test::cached_volume(path);
        for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
            HistogramSettings settings;
            settings.bins = 48;
            settings.step = 0.9;
            settings.ray_spacing = 2.5;
            settings.interpolation = interpolation;
            const Tfs tfs = tf_cases(volume, settings);
            for (std::size_t i : {0u, 1u})
                expect_slab_marches_agree(volume, tfs.list[i].second, settings, {2, 3}, true,
                                          std::string(path) + " " + to_string(interpolation) + " " +
                                              tfs.list[i].first,
                                          totals);
        }
    }
    EXPECT_LT(totals.sampled, totals.samples);
}

TEST(DatasetsSlabAdaptive, EverySharedDatasetMatchesTheFullMarches) {
    VISHIST_REQUIRE_DATASETS();
    for (const char* path : {"cthead/CThead.nhdr", "lidc2_chest_ct/LIDC2.nhdr", "engine/engine.nhdr",
                             "mri_colin27/ch2.nhdr", "neghip/neghip.nhdr", "headsq_quarter_mri/headsq_quarter.nhdr"}) {
        const Volume& volume = test::cached_volume(path);
        Totals totals;
        for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
            HistogramSettings settings;
            settings.bins = 64;
            settings.ray_spacing = 3.0;
            settings.interpolation = interpolation;
            const TfTable tf = test::air_clear_tf(settings.tf_entries, 0.25);
            expect_slab_marches_agree(volume, tf, settings, {3}, interpolation == Interpolation::Trilinear,
                                      std::string(path) + " " + to_string(interpolation), totals);
        }
        EXPECT_LT(totals.sampled, totals.samples) << path;
    }
}

}  // namespace
}  // namespace vh

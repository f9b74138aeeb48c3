// The count cache (render/count_cache.hpp): a later TF with the same views and sampling settings reuses the counts
// and runs the sums-only march, bit for bit what the counting march gives; a different view, step, ray spacing,
// bin count or interpolation does not reuse them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/histogram_engine.hpp"
#include "render/visibility.hpp"
#include "render/visibility_packet_sums.hpp"
#include "support/cl_fixture.hpp"
#include "support/histogram_expect.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

const Volume& neghip() { return test::cached_volume("data/neghip.nhdr"); }

// Clear below `cut`, a bump above: a different `cut` is a different TF with the same counts.
TfTable bump_tf(int entries, double cut) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = x < cut ? 0.0 : 0.02 + 0.4 * std::exp(-std::pow((x - cut - 0.15) / 0.1, 2));
    }
    return tf;
}

void expect_same(const std::vector<ViewHistogram>& a, const std::vector<ViewHistogram>& b,
                 const std::string& what) {
    test::expect_same_histograms(a, b, what);
}

TEST(CountCache, ASecondTfReusesTheCountsAndEqualsTheCountingMarchBitForBit) {
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.sums_only_min_clear = 0.0;  // the sums-only march whatever the share of clear bricks
    KernelConfig uncached_config = config;
    uncached_config.count_cache = false;
    HistogramEngine cached(test::runtime(), neghip(), config);
    HistogramEngine uncached(cached.device_volume(), uncached_config);
    HistogramSettings settings;
    settings.ray_spacing = 1.5;
    const std::vector<View> views = {{30, 20}, {200, -35}};
    for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
        settings.interpolation = interpolation;
        for (int t = 0; t < 4; ++t) {
            const TfTable tf = bump_tf(settings.tf_entries, 0.1 + 0.15 * t);
            const auto a = cached.compute(tf, settings, views);
            EXPECT_EQ(cached.last_timing().counts_cached, t > 0);
            expect_same(a, uncached.compute(tf, settings, views), to_string(interpolation) + " tf " + std::to_string(t));
            EXPECT_FALSE(uncached.last_timing().counts_cached);
            if (t > 0) EXPECT_LT(cached.last_timing().samples_sampled, cached.last_timing().samples);
        }
    }
    EXPECT_EQ(cached.count_cache().size(), 2u);
    EXPECT_EQ(uncached.count_cache().size(), 0u);
    // Two keys of two views of 32 bins: counts of 2 x 32 x 8 bytes and two VhViews each.
    EXPECT_GE(cached.count_cache().bytes(), 2 * (2 * 32 * 8 + 2 * sizeof(VhView)));
    EXPECT_LT(cached.count_cache().bytes(), 4096u);
}

TEST(CountCache, ADifferentViewStepSpacingBinsOrInterpolationDoesNotReuse) {
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.sums_only_min_clear = 0.0;
    HistogramEngine engine(test::runtime(), neghip(), config);
    KernelConfig uncached_config = engine.config();
    uncached_config.count_cache = false;
    HistogramEngine reference(engine.device_volume(), uncached_config);
    HistogramSettings base;
    base.ray_spacing = 2.0;
    const std::vector<View> views = {{40, 10}};
    const TfTable first = bump_tf(base.tf_entries, 0.2), second = bump_tf(base.tf_entries, 0.4);
    engine.compute(first, base, views);
    ASSERT_FALSE(engine.last_timing().counts_cached);
    struct Variant {
        const char* what;
        HistogramSettings settings;
        std::vector<View> views;
    };
    std::vector<Variant> variants;
    variants.push_back({"view", base, {{41, 10}}});
    variants.push_back({"two views", base, {{40, 10}, {40, 10}}});
    variants.push_back({"step", base, views});
    variants.back().settings.step = 0.75;
    variants.push_back({"ray spacing", base, views});
    variants.back().settings.ray_spacing = 2.5;
    variants.push_back({"bins", base, views});
    variants.back().settings.bins = 64;
    variants.push_back({"interpolation", base, views});
    variants.back().settings.interpolation = Interpolation::Nearest;
    for (const Variant& v : variants) {
        // Each variant's first compute counts (a new key) and is right; its second TF then reuses its own counts.
        expect_same(engine.compute(second, v.settings, v.views), reference.compute(second, v.settings, v.views),
                    v.what);
        EXPECT_FALSE(engine.last_timing().counts_cached) << v.what;
        expect_same(engine.compute(first, v.settings, v.views), reference.compute(first, v.settings, v.views), v.what);
        EXPECT_TRUE(engine.last_timing().counts_cached) << v.what;
    }
    // The first key is still held (up to CountCache::capacity), and early termination does not change the counts.
    HistogramSettings with_ert = base;
    with_ert.ert = 0.05;
    expect_same(engine.compute(second, with_ert, views), reference.compute(second, with_ert, views), "ert");
    EXPECT_TRUE(engine.last_timing().counts_cached);
    EXPECT_EQ(engine.count_cache().size(), variants.size() + 1);
}

TEST(CountCache, BelowTheClearShareTheCountingMarchRunsAgain) {
    // A TF clear nowhere: no brick is clear, so with any positive threshold the counts are not used and the
    // counting march runs (same histograms); with threshold 0 the sums-only march runs.
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.sums_only_min_clear = 0.05;
    HistogramEngine engine(test::runtime(), neghip(), config);
    KernelConfig always = config;
    always.sums_only_min_clear = 0.0;
    HistogramEngine eager(engine.device_volume(), always);
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    TfTable dense = bump_tf(settings.tf_entries, 0.0);
    const std::vector<View> views = {{15, 25}};
    const auto first = engine.compute(dense, settings, views);
    const auto second = engine.compute(dense, settings, views);
    EXPECT_FALSE(engine.last_timing().counts_cached);
    EXPECT_EQ(engine.last_timing().clear_brick_share, 0.0);
    expect_same(second, first, "dense, counting again");
    eager.compute(dense, settings, views);
    expect_same(eager.compute(dense, settings, views), first, "dense, sums only");
    EXPECT_TRUE(eager.last_timing().counts_cached);
    // A TF clear below 0.5 of the range: neghip's air is clear, so most bricks are.
    const auto clear_air = engine.compute(bump_tf(settings.tf_entries, 0.5), settings, views);
    EXPECT_TRUE(engine.last_timing().counts_cached);
    EXPECT_GT(engine.last_timing().clear_brick_share, 0.05);
    EXPECT_EQ(clear_air.front().count, first.front().count);
}

TEST(CountCache, ThePacketSumsMarchEqualsTheFullMarchForEveryPacketShapeAndView) {
    // visibility_packet_sums.cl (a later TF on the CPU layout) in 16 x 1, 8 x 2, 4 x 4 and 2 x 8 packets and tiles
    // of one and several packets: bitwise the full march's sums, ray opacity and terminated rays on oblique views,
    // views along each axis (the axis-z plane caches), straight down and up, trilinear and nearest, ERT 0 and 0.05;
    // it samples fewer than all samples.
    KernelConfig base = default_kernel_config(test::runtime().info().type);
    base.group_width = base.group_height = 1;  // the CPU layout the packet kernels need
    base.packet_kernel = true;
    base.sums_only_min_clear = 0.0;
    KernelConfig full_config = base;
    full_config.count_cache = false;
    full_config.packet_kernel = false;  // visibility.cl's full march: the reference
    const Volume& volume = test::cached_volume("data/headsq_quarter.nhdr");
    HistogramEngine full(test::runtime(), volume, full_config);
    const std::vector<View> views = {{37, 23}, {0, 0}, {90, 0}, {0, 90}, {0, -90}, {200, -40}};
    struct Shape {
        int width, tile_width, tile_height;
    };
    for (const Shape shape : {Shape{16, 16, 1}, Shape{8, 8, 2}, Shape{4, 8, 8}, Shape{2, 4, 16}}) {
        KernelConfig config = base;
        config.packet_width = shape.width;
        config.packet_tile_width = shape.tile_width;
        config.packet_tile_height = shape.tile_height;
        HistogramEngine engine(full.device_volume(), config);
        ASSERT_TRUE(uses_packet_sums_kernel(volume, engine.config()));
        for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
            HistogramSettings settings;
            settings.ray_spacing = 1.5;
            settings.interpolation = interpolation;
            const std::string what = std::to_string(shape.width) + "-wide packets, tile " +
                                     std::to_string(shape.tile_width) + "x" + std::to_string(shape.tile_height) +
                                     " " + to_string(interpolation);
            engine.compute(bump_tf(settings.tf_entries, 0.1), settings, views);  // counts
            for (double ert : {0.0, 0.05}) {
                settings.ert = ert;
                for (double cut : {0.25, 0.45}) {
                    TfTable tf = bump_tf(settings.tf_entries, cut);
                    for (int i = 0; i < tf.entries; ++i) {
                        if (cut > 0.3) tf.alpha[i] = std::min(1.0, 8 * tf.alpha[i]);  // opaque: rays stop at T = 0
                        else if (i >= tf.entries / 2) tf.alpha[i] = 0.0;  // a band: clear above it too, so runs
                                                                          // with a sum end in clear bricks
                    }
                    const auto a = engine.compute(tf, settings, views);
                    EXPECT_TRUE(engine.last_timing().counts_cached) << what;
                    EXPECT_LT(engine.last_timing().samples_sampled, engine.last_timing().samples) << what;
                    expect_same(a, full.compute(tf, settings, views),
                                what + " ert " + std::to_string(ert) + " cut " + std::to_string(cut));
                }
            }
        }
    }
}

TEST(CountCache, ARunWithASumEndsWhereAClearBrickOfAnotherBinBegins) {
    // Two slabs meeting at a brick face (x = 24): 200 below, 100 above, a TF clear at 100 only. Along x the last
    // sample before the face interpolates 150 (opacity > 0) and the brick after it is clear and of one other bin:
    // the sums-only marches must end that run there without a sample (scalar and packet), as the full march does.
    Volume volume = test::constant_volume({48, 16, 16}, 100);
    volume.path = "<two slabs>";
    for (std::int64_t i = 0; i < volume.voxel_count(); ++i)
        if (i % 48 < 24) volume.data.data()[i] = std::byte{200};
    TfTable tf = bump_tf(256, 0.3);
    for (double& a : tf.alpha) a = a > 0 ? 0.01 : 0.0;
    const std::vector<View> views = {{90, 0}, {-90, 0}, {80, 7}};
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.sums_only_min_clear = 0.0;
    KernelConfig full_config = config, scalar_config = config;
    full_config.count_cache = false;
    scalar_config.packet_kernel = false;
    HistogramEngine full(test::runtime(), volume, full_config);
    HistogramEngine packet(full.device_volume(), config), scalar(full.device_volume(), scalar_config);
    HistogramSettings settings;
    settings.ray_spacing = 1.0;
    const auto reference = full.compute(tf, settings, views);
    for (HistogramEngine* engine : {&packet, &scalar}) {
        engine->compute(bump_tf(256, 0.1), settings, views);  // the counts
        expect_same(engine->compute(tf, settings, views), reference,
                    engine == &packet ? "packet sums" : "scalar sums");
        EXPECT_TRUE(engine->last_timing().counts_cached);
        EXPECT_GT(engine->last_timing().clear_brick_share, 0.4);
    }
    EXPECT_TRUE(uses_packet_sums_kernel(volume, packet.config()) || !packet.config().packet_kernel);
    EXPECT_GT(reference.front().visibility_sum.back(), 0.0);  // the 200 slab is seen
}

TEST(CountCache, ARayStopsWhereTCanNoLongerChangeABitOfTheHistogram) {
    // Seeded values 180..187 (bin 22 of 32, opacity 0.1) in the first 20 slices, then 96..103 (bin 12, opacities
    // 0.2-0.4; one corner voxel of 0 and one of 255 set the range): along z a ray's last run starts behind the
    // first slab, so its sum has any fixed-point fraction, and it is long, T falling by 0.6-0.8 a step. The packet
    // sums-only march stops a ray once the rest of it (at most T) can change neither that run's fixed-point sum
    // nor the ray opacity; where the rest would still move the run across a rounding step it must go on. Bitwise
    // the full march, with fewer samples read.
    Volume volume = test::constant_volume({24, 24, 200}, 100);
    std::uint32_t seed = 12345;
    for (std::int64_t i = 0; i < volume.voxel_count(); ++i) {
        seed = seed * 1664525u + 1013904223u;
        const bool front = i < 20 * 24 * 24;
        volume.data.data()[i] = std::byte{static_cast<unsigned char>((front ? 180 : 96) + (seed >> 29))};
    }
    volume.data.data()[0] = std::byte{0};
    volume.data.data()[volume.voxel_count() - 1] = std::byte{255};
    TfTable tf;
    tf.entries = 256;
    tf.alpha.assign(256, 0.0);
    for (int v = 96; v < 104; ++v) tf.alpha[v] = 0.2 + 0.025 * (v - 96);
    for (int v = 180; v < 188; ++v) tf.alpha[v] = 0.1;
    KernelConfig config = default_kernel_config(test::runtime().info().type);
    config.group_width = config.group_height = 1;  // the CPU layout the packet kernels need
    config.packet_kernel = true;
    config.sums_only_min_clear = 0.0;  // no brick is clear
    KernelConfig full_config = config;
    full_config.count_cache = false;
    HistogramEngine full(test::runtime(), volume, full_config), packet(full.device_volume(), config);
    ASSERT_TRUE(uses_packet_sums_kernel(volume, packet.config()));
    HistogramSettings settings;
    settings.ray_spacing = 0.5;
    const std::vector<View> views = {{0, 0}, {0, 180}, {3, 4}};
    packet.compute(tf, settings, views);  // the counts
    const auto sums_only = packet.compute(tf, settings, views);
    EXPECT_TRUE(packet.last_timing().counts_cached);
    EXPECT_LT(packet.last_timing().samples_sampled, packet.last_timing().samples * 3 / 4);  // measured 64 %
    expect_same(sums_only, full.compute(tf, settings, views), "one run per ray");
}

TEST(CountCache, HoldsAtMostItsCapacityDroppingTheOldest) {
    CountCache cache;
    VisibilityInputs in;
    in.launch.bins = 4;
    in.launch.entries = 16;
    in.views.resize(1);
    for (int i = 0; i < static_cast<int>(CountCache::capacity) + 3; ++i) {
        in.launch.samples = 10 + i;
        cache.store(CountCache::key_of(in, Interpolation::Trilinear, true), {std::uint64_t(i), 0, 0, 0});
    }
    EXPECT_EQ(cache.size(), CountCache::capacity);
    in.launch.samples = 10;  // the first three were dropped
    EXPECT_EQ(cache.find(CountCache::key_of(in, Interpolation::Trilinear, true)), nullptr);
    in.launch.samples = 10 + static_cast<int>(CountCache::capacity) + 2;
    const auto* last = cache.find(CountCache::key_of(in, Interpolation::Trilinear, true));
    ASSERT_NE(last, nullptr);
    EXPECT_EQ((*last)[0], CountCache::capacity + 2);
    EXPECT_EQ(cache.find(CountCache::key_of(in, Interpolation::Nearest, true)), nullptr);
    EXPECT_EQ(cache.find(CountCache::key_of(in, Interpolation::Trilinear, false)), nullptr);
    in.launch.ert = 0.5f;  // TF-side fields are not part of the key
    in.launch.tf_rows = 3;
    EXPECT_NE(cache.find(CountCache::key_of(in, Interpolation::Trilinear, true)), nullptr);
}

}  // namespace
}  // namespace vh

// The session's pool of per-view run caches: least recently used dropped at the view capacity and the byte budget.
#include <gtest/gtest.h>

#include "api/run_cache_pool.hpp"
#include "io/volume_reader.hpp"
#include "support/cl_fixture.hpp"

namespace {

TEST(RunCachePool, DropsTheLeastRecentlyUsed) {
    const vh::Volume volume = vh::read_volume(VISHIST_PROJECT_DIR "/data/neghip.nhdr");
    vh::ClRuntime& runtime = vh::test::runtime();
    const vh::KernelConfig config = vh::default_kernel_config(runtime.info().type);
    vh::HistogramSettings settings;
    settings.ray_spacing = 2.0;
    vh::TfTable ramp = vh::sample_table(vh::ramp_transfer_function(), 256, 0, 255);

    const auto device_volume = vh::upload_volume(runtime, volume);
    vishist::detail::RunCachePool by_count(device_volume, config, 2, ~std::uint64_t{0});
    vh::HistogramEngine* first = &by_count.engine_for({0, 0});
    by_count.engine_for({90, 0});
    EXPECT_EQ(&by_count.engine_for({0, 0}), first);  // found again, now the most recent
    by_count.engine_for({180, 0});                    // drops (90, 0)
    EXPECT_EQ(by_count.size(), 2u);
    EXPECT_EQ(&by_count.engine_for({0, 0}), first);

    // A budget that holds one view's caches but not two. They are the run cache (runs, per-ray offsets) and, once
    // one TF is evaluated alone, its compaction for single_tf.cl.
    vh::HistogramEngine probe(device_volume, config);
    probe.compute_many({ramp}, settings, {0, 0});
    const std::uint64_t runs_bytes = probe.run_cache_info()->runs * 4 + (probe.run_cache_info()->rays + 1) * 8;
    const std::uint64_t one_view = probe.cached_device_bytes();
    EXPECT_GE(one_view, runs_bytes);
    vishist::detail::RunCachePool by_bytes(device_volume, config, 100, one_view * 3 / 2);
    for (double yaw : {0.0, 45.0, 90.0}) {
        vh::HistogramEngine& e = by_bytes.engine_for({yaw, 0});
        e.compute_many({ramp}, settings, {yaw, 0});
        by_bytes.trim();
    }
    // Each engine holds about one view's caches (the volume is shared): only the latest fits the budget.
    EXPECT_EQ(by_bytes.size(), 1u);
    EXPECT_GT(by_bytes.bytes(), one_view / 2);
    EXPECT_LE(by_bytes.bytes(), one_view * 3 / 2);
}

}  // namespace

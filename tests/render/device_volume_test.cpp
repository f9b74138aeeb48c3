// One device copy of a volume serves every kernel over it: uploads are counted, results match separate uploads.
#include <gtest/gtest.h>

#include "core/interval.hpp"
#include "io/volume_reader.hpp"
#include "render/device_volume.hpp"
#include "render/histogram_engine.hpp"
#include "render/slice_counts.hpp"
#include "render/volume_renderer.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TEST(DeviceVolume, CachesTheValueRangeOfTheVolume) {
    Volume volume = test::constant_volume({4, 3, 2}, 7.0);
    volume.data[5] = std::byte{2};
    volume.data[11] = std::byte{200};
    const DeviceVolume device(test::runtime(), volume);
    EXPECT_EQ(device.min_max(), std::make_pair(2.0, 200.0));
    EXPECT_EQ(device.value_range(std::nullopt), std::make_pair(2.0, 200.0));
    EXPECT_EQ(device.value_range(std::make_pair(-1.0, 5.0)), std::make_pair(-1.0, 5.0));
    EXPECT_EQ(&device.volume(), &volume);
}

// The sweep's work (histograms of V views, the run cache of a GA, slice counts, the centre rendering) on one
// device volume uploads the volume once.
TEST(DeviceVolume, ASweepWithItsRenderingUploadsOnce) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    const TransferFunction tf = read_transfer_function((test::project_dir() / "data/neghip.tf.json").string());
    ClRuntime& runtime = test::runtime();
    const std::uint64_t before = runtime.volume_uploads();
    const std::shared_ptr<const DeviceVolume> device = upload_volume(runtime, volume);
    EXPECT_EQ(runtime.volume_uploads(), before + 1);

    HistogramEngine engine(device);
    HistogramSettings settings;
    settings.step = 2.0;
    settings.ray_spacing = 2.0;
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = sample_table(tf, settings.tf_entries, lo, hi);
    const std::vector<ViewHistogram> shared = engine.compute(table, settings, view_sweep(4, 0.0));
    const std::vector<ViewHistogram> population = engine.compute_many({table, table}, settings, View{30, 10});
    const std::vector<std::uint64_t> slices = slice_counts(engine, settings, View{30, 10}, Interval{0.2, 0.6});
    RenderSettings render;
    render.size = std::make_pair(32, 32);
    VolumeRenderer renderer(engine.device_volume());
    const RgbImage image = renderer.render(tf, render, View{0, 0});
    EXPECT_EQ(runtime.volume_uploads(), before + 1) << "every consumer must share the one upload";
    EXPECT_EQ(engine.device_volume().get(), device.get());

    // The same numbers as an engine with its own upload (which counts one more).
    HistogramEngine own(runtime, volume);
    EXPECT_EQ(runtime.volume_uploads(), before + 2);
    const std::vector<ViewHistogram> separate = own.compute(table, settings, view_sweep(4, 0.0));
    ASSERT_EQ(shared.size(), separate.size());
    for (std::size_t i = 0; i < shared.size(); ++i) {
        EXPECT_EQ(shared[i].visibility_sum, separate[i].visibility_sum);
        EXPECT_EQ(shared[i].count, separate[i].count);
    }
    EXPECT_EQ(population[0].count, population[1].count);
    std::uint64_t slice_total = 0;
    for (auto n : slices) slice_total += n;
    EXPECT_GT(slice_total, 0u);
    EXPECT_EQ(image.width(), 32);
}

}  // namespace
}  // namespace vh

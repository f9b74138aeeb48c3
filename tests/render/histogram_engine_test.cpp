// Sweep tests: one launch for all V views equals V separate one-view computations, bit for bit, on neghip.
#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

TEST(SweepTest, BatchedViewsEqualSeparateViews) {
    const Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
    TransferFunction tf = read_transfer_function((test::project_dir() / "data/neghip.tf.json").string());
    HistogramSettings settings;
    settings.step = 2.0;
    settings.ray_spacing = 2.0;
    HistogramEngine engine(test::runtime(), volume);
    const auto [lo, hi] = engine.value_range(settings);
    const TfTable table = sample_table(tf, settings.tf_entries, lo, hi);
    const std::vector<View> views = view_sweep(12, 10.0);
    const std::vector<ViewHistogram> batch = engine.compute(table, settings, views);
    ASSERT_EQ(batch.size(), views.size());
    for (std::size_t i = 0; i < views.size(); ++i) {
        const ViewHistogram single = engine.compute(table, settings, {views[i]}).front();
        EXPECT_EQ(batch[i].view.yaw, views[i].yaw);
        EXPECT_EQ(batch[i].visibility_sum, single.visibility_sum) << "view " << i;
        EXPECT_EQ(batch[i].count, single.count) << "view " << i;
        EXPECT_EQ(batch[i].visibility, single.visibility) << "view " << i;
        EXPECT_EQ(batch[i].ray_opacity_sum, single.ray_opacity_sum) << "view " << i;
    }
    // Different views see different histograms (the sweep is not one view repeated).
    EXPECT_NE(batch[0].visibility_sum, batch[3].visibility_sum);
}

}  // namespace
}  // namespace vh

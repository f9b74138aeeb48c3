// The linked views' CPU pass against the CPU reference: over the histogram's ray grid the pixels' bin visibilities
// add up to the view's S_b; one ray's samples composite as docs/semantics.md says.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "render/cpu_reference.hpp"
#include "serve/ray_bins.hpp"
#include "support/test_support.hpp"
#include "tf/transfer_function.hpp"

namespace vh::serve {
namespace {

TfTable bump_table(int entries) {
    TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {0.3, 0.05}, {0.5, 0.6}, {0.7, 0.1}, {1.0, 0.9}};
    return sample_table(tf, entries, 0.0, 255.0);
}

TEST(RayBins, PixelsSumToTheReferenceHistogramForEveryView) {
    const Volume& volume = test::cached_volume("data/neghip.nhdr");
    for (const Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest})
        for (const View view : {View{0, 0}, View{30, 20}, View{90, 0}, View{200, -45}}) {
            HistogramSettings settings;
            settings.interpolation = interpolation;
            settings.bins = 24;
            settings.step = 0.75;
            settings.range = std::make_pair(0.0, 255.0);
            const TfTable table = bump_table(settings.tf_entries);
            const ViewHistogram reference = reference_histogram(volume, table, settings, view);
            const RayBins bins = ray_bins(volume, table, settings, view, std::nullopt);
            const std::size_t plane = static_cast<std::size_t>(bins.width) * bins.height;
            for (int b = 0; b < settings.bins; ++b) {
                double sum = 0.0;
                for (std::size_t p = 0; p < plane; ++p) sum += bins.visibility[b * plane + p];
                EXPECT_NEAR(sum, reference.visibility_sum[b], 1e-10 * reference.visibility_sum[b] + 1e-12)
                    << "bin " << b << " view " << view.yaw << "," << view.pitch;
            }
        }
}

TEST(RayBins, ARaysSamplesCompositeFrontToBackAndMatchItsPixel) {
    const Volume& volume = test::cached_volume("data/neghip.nhdr");
    HistogramSettings settings;
    settings.range = std::make_pair(0.0, 255.0);
    settings.ert = 0.2;
    const TfTable table = bump_table(settings.tf_entries);
    const auto size = std::make_pair(40, 30);
    const RayBins bins = ray_bins(volume, table, settings, {30, 20}, size);
    ASSERT_EQ(bins.width, 40);
    ASSERT_EQ(bins.height, 30);
    int with_samples = 0;
    for (const auto [x, y] : {std::pair{20, 15}, std::pair{16, 12}, std::pair{24, 18}, std::pair{0, 0}}) {
        const std::vector<RaySample> samples = ray_samples(volume, table, settings, {30, 20}, size, x, y);
        with_samples += samples.empty() ? 0 : 1;
        double t = 1.0;
        std::vector<double> per_bin(static_cast<std::size_t>(settings.bins), 0.0);
        int last_k = -1;
        for (const RaySample& s : samples) {
            EXPECT_GT(s.k, last_k);
            last_k = s.k;
            EXPECT_EQ(s.transmittance, t);
            if (t < settings.ert) EXPECT_EQ(s.visibility, 0.0);  // terminated: counted, not composited
            else EXPECT_EQ(s.visibility, t * s.alpha);
            if (t >= settings.ert) t *= 1.0 - s.alpha;
            per_bin[static_cast<std::size_t>(s.bin)] += s.visibility;
        }
        const std::size_t plane = 40u * 30u;
        for (int b = 0; b < settings.bins; ++b)
            EXPECT_DOUBLE_EQ(per_bin[b], bins.visibility[b * plane + static_cast<std::size_t>(y) * 40 + x]);
    }
    EXPECT_EQ(with_samples, 3);  // the corner ray misses the box
    EXPECT_THROW(ray_samples(volume, table, settings, {30, 20}, size, 40, 0), UsageError);
}

}  // namespace
}  // namespace vh::serve

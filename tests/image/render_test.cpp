// Volume rendering tests: slab and two-layer closed forms (pixel = Σ c·v + T·background), OpenCL vs CPU render,
// the link to the histograms (Σ pixels = Σ visibility for white), and deterministic PNG bytes.
#include <cmath>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "image/image.hpp"
#include "render/cpu_reference.hpp"
#include "render/cpu_render.hpp"
#include "render/histogram_engine.hpp"
#include "render/volume_renderer.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

// A 9 x 9 ray grid whose central ray (4, 4) runs down the z axis of a thin volume; the others miss it.
RenderSettings single_ray_settings(const Volume& volume, double step) {
    RenderSettings s;
    s.step = step;
    double e2 = 0.0;
    for (int a = 0; a < 3; ++a) e2 += std::pow(volume.dims[a] * volume.spacing[a], 2);
    const double radius = std::sqrt(e2) / 2.0;
    s.ray_spacing = 2.0 * radius / 8.5;  // W = ceil(8.5) = 9 (spacing 1)
    return s;
}

long samples_through(const Volume& volume, double step) {
    double e2 = 0.0;
    for (int a = 0; a < 3; ++a) e2 += std::pow(volume.dims[a] * volume.spacing[a], 2);
    const double r = std::sqrt(e2) / 2.0, ez = volume.dims[2] * volume.spacing[2];
    return static_cast<long>(std::floor((r + ez / 2) / step - 0.5)) - static_cast<long>(std::ceil((r - ez / 2) / step - 0.5)) + 1;
}

TransferFunction constant_tf(double alpha, std::array<double, 3> rgb) {
    TransferFunction tf;
    tf.opacity = {{0.0, alpha}, {1.0, alpha}};
    tf.color = {{0.0, rgb}, {1.0, rgb}};
    tf.source = "constant";
    return tf;
}

// (1 - a)^(step n), stably.
double transmitted(double alpha, double exponent) { return alpha >= 1.0 ? 0.0 : std::exp(exponent * std::log1p(-alpha)); }

void expect_pixel(const RgbImage& image, int x, int y, const std::array<double, 3>& expected, double tol,
                  const std::string& what) {
    const Rgb p = image.at(x, y);
    EXPECT_NEAR(p.r, expected[0], tol) << what;
    EXPECT_NEAR(p.g, expected[1], tol) << what;
    EXPECT_NEAR(p.b, expected[2], tol) << what;
}

struct SlabCase {
    double alpha;
    std::int64_t length;
    double step;
};
class RenderSlabTest : public ::testing::TestWithParam<SlabCase> {};

TEST_P(RenderSlabTest, PixelIsColourTimesRayVisibilityPlusBackground) {
    const SlabCase c = GetParam();
    const Volume volume = test::constant_volume({2, 2, c.length}, 9.0);
    RenderSettings settings = single_ray_settings(volume, c.step);
    settings.background = {0.1, 0.2, 0.9};
    const std::array<double, 3> rgb{0.8, 0.4, 0.05};
    const TransferFunction tf = constant_tf(c.alpha, rgb);
    const long n = samples_through(volume, c.step);
    const double through = transmitted(c.alpha, c.step * n);
    std::array<double, 3> expected;
    for (int k = 0; k < 3; ++k) expected[k] = rgb[k] * (1.0 - through) + settings.background[k] * through;

    VolumeRenderer renderer(test::runtime(), volume);
    const RgbImage gpu = renderer.render(tf, settings, {0.0, 0.0});
    const RgbImage cpu = cpu_render(volume, tf, settings, {0.0, 0.0});
    ASSERT_EQ(gpu.width(), 9);
    ASSERT_EQ(gpu.height(), 9);
    const std::string what = "alpha " + std::to_string(c.alpha) + " n " + std::to_string(n) + " step " + std::to_string(c.step);
    expect_pixel(gpu, 4, 4, expected, 2e-6, "OpenCL " + what);
    expect_pixel(cpu, 4, 4, expected, 2e-6, "CPU " + what);
    // Rays that miss show the background exactly.
    expect_pixel(gpu, 0, 0, settings.background, 1e-7, "background (as float)");
    expect_pixel(cpu, 8, 8, settings.background, 1e-7, "background (as float)");
}

INSTANTIATE_TEST_SUITE_P(Extremes, RenderSlabTest,
                         ::testing::Values(SlabCase{1.0, 1, 1.0}, SlabCase{1.0, 500, 1.0}, SlabCase{1e-7, 1, 1.0},
                                           SlabCase{1e-7, 20000, 1.0}, SlabCase{1.0 - 1e-7, 100, 1.0},
                                           SlabCase{0.5, 100, 0.0625}, SlabCase{0.01, 2000, 1.0},
                                           SlabCase{0.3, 400, 4.0}, SlabCase{0.02, 300, 0.25}));

struct LayerCase {
    double front, back, step;
};
class RenderTwoLayerTest : public ::testing::TestWithParam<LayerCase> {};

TEST_P(RenderTwoLayerTest, BackColourIsAttenuatedByTheFront) {
    const LayerCase c = GetParam();
    Volume volume = test::constant_volume({2, 2, 200}, 0.0);
    for (std::int64_t k = 100; k < 200; ++k)
        for (int i = 0; i < 4; ++i) volume.data[static_cast<std::size_t>(k * 4 + i)] = std::byte{255};
    RenderSettings settings = single_ray_settings(volume, c.step);
    settings.tf_entries = 2;
    settings.interpolation = Interpolation::Nearest;
    settings.background = {0.0, 0.5, 1.0};
    const std::array<double, 3> c1{1.0, 0.0, 0.0}, c2{0.2, 0.9, 0.3};
    TransferFunction tf;  // entry centres x = 0.25 (front value 0) and 0.75 (back value 255)
    tf.opacity = {{0.25, c.front}, {0.75, c.back}};
    tf.color = {{0.25, c1}, {0.75, c2}};

    // The samples in each layer, from the histogram reference (counts depend on the geometry only).
    HistogramSettings hs;
    hs.bins = 2;
    hs.tf_entries = 2;
    hs.step = c.step;
    hs.ray_spacing = settings.ray_spacing;
    hs.interpolation = Interpolation::Nearest;
    TfTable table;
    table.entries = 2;
    table.alpha = {0.0, 0.0};
    const ViewHistogram counts = reference_histogram(volume, table, hs, {0.0, 0.0});
    const double n1 = static_cast<double>(counts.count[0]), n2 = static_cast<double>(counts.count[1]);
    ASSERT_GT(n1, 0);
    ASSERT_GT(n2, 0);
    const double t1 = transmitted(c.front, c.step * n1), t2 = transmitted(c.back, c.step * n2);
    std::array<double, 3> expected;
    for (int k = 0; k < 3; ++k) expected[k] = c1[k] * (1 - t1) + t1 * c2[k] * (1 - t2) + t1 * t2 * settings.background[k];

    VolumeRenderer renderer(test::runtime(), volume);
    const std::string what = "front " + std::to_string(c.front) + " back " + std::to_string(c.back);
    expect_pixel(renderer.render(tf, settings, {0.0, 0.0}), 4, 4, expected, 2e-6, "OpenCL " + what);
    expect_pixel(cpu_render(volume, tf, settings, {0.0, 0.0}), 4, 4, expected, 2e-6, "CPU " + what);
}

INSTANTIATE_TEST_SUITE_P(Layers, RenderTwoLayerTest,
                         ::testing::Values(LayerCase{0.01, 0.5, 1.0}, LayerCase{1e-7, 1.0, 1.0},
                                           LayerCase{1.0 - 1e-7, 0.3, 1.0}, LayerCase{0.2, 0.2, 0.0625},
                                           LayerCase{0.05, 0.9, 4.0}, LayerCase{1.0, 0.5, 1.0}));

// A smooth blob with anisotropic spacing, so interpolation, gradients and oblique rays all matter.
Volume blob_volume() {
    Volume v;
    v.path = "<blob>";
    v.dims = {20, 24, 18};
    v.spacing = {1.0, 0.8, 1.3};
    v.type = VoxelType::UInt8;
    v.data.resize(20 * 24 * 18);
    for (int k = 0; k < 18; ++k)
        for (int j = 0; j < 24; ++j)
            for (int i = 0; i < 20; ++i) {
                const double x = (i - 9.5) / 9.0, y = (j - 11.5) / 11.0, z = (k - 8.5) / 8.0;
                const double f = std::exp(-2.5 * (x * x + y * y + z * z)) + 0.3 * std::exp(-30 * ((x - 0.4) * (x - 0.4) + y * y));
                v.data[static_cast<std::size_t>(i + 20 * (j + 24 * k))] = std::byte{static_cast<unsigned char>(std::min(255.0, 230 * f))};
            }
    return v;
}

TransferFunction blob_tf() {
    TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {0.2, 0.0}, {0.4, 0.15}, {0.6, 0.02}, {0.8, 0.5}, {1.0, 0.9}};
    tf.color = {{0.0, {0.1, 0.2, 0.9}}, {0.5, {0.2, 0.9, 0.3}}, {1.0, {1.0, 0.3, 0.1}}};
    return tf;
}

TEST(RenderTest, OpenClMatchesCpuRender) {
    const Volume volume = blob_volume();
    const TransferFunction tf = blob_tf();
    VolumeRenderer renderer(test::runtime(), volume);
    for (bool shading : {false, true})
        for (Interpolation interpolation : {Interpolation::Trilinear, Interpolation::Nearest}) {
            RenderSettings s;
            s.shading = shading;
            s.interpolation = interpolation;
            s.step = 0.5;
            s.size = std::make_pair(48, 40);
            s.background = {0.05, 0.05, 0.1};
            const View view{33.0, -21.0};
            const RgbImage gpu = renderer.render(tf, s, view), cpu = cpu_render(volume, tf, s, view);
            ASSERT_EQ(gpu.width(), 48);
            ASSERT_EQ(gpu.height(), 40);
            int off = 0;
            double worst = 0.0;
            for (std::size_t i = 0; i < gpu.data().size(); ++i) {
                const double d = std::abs(gpu.data()[i] - cpu.data()[i]);
                worst = std::max(worst, d);
                off += d > 1e-4;
            }
            // float trilinear on the device may pick the neighbouring TF entry at an entry edge: rare and small.
            EXPECT_LT(off, static_cast<int>(gpu.data().size() / 100)) << "shading " << shading;
            EXPECT_LT(worst, 0.05) << "shading " << shading;
        }
}

TEST(RenderTest, WhiteRenderSumsToTheHistogramVisibility) {
    // With colour 1 and a black background a pixel is 1 - T_final, so the image sums to Σ_b S_b of the histogram.
    const Volume volume = blob_volume();
    TransferFunction tf = blob_tf();
    tf.color.clear();
    RenderSettings rs;
    HistogramSettings hs;
    const View view{120.0, 15.0};
    VolumeRenderer renderer(test::runtime(), volume);
    const RgbImage image = renderer.render(tf, rs, view);
    HistogramEngine engine(test::runtime(), volume);
    const auto [lo, hi] = engine.value_range(hs);
    const ViewHistogram h = engine.compute(sample_table(tf, hs.tf_entries, lo, hi), hs, {view}).front();
    double pixels = 0.0, visibility = 0.0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) pixels += image.at(x, y).r;
    for (double s : h.visibility_sum) visibility += s;
    ASSERT_GT(visibility, 1.0);
    EXPECT_NEAR(pixels, visibility, 1e-5 * visibility);
}

std::string file_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RenderTest, ImagesAreDeterministic) {
    const Volume volume = blob_volume();
    const TransferFunction tf = blob_tf();
    RenderSettings s;
    s.shading = true;
    s.size = std::make_pair(64, 64);
    const auto dir = test::temp_dir("render-determinism");
    {
        VolumeRenderer renderer(test::runtime(), volume);
        write_png(renderer.render(tf, s, {10.0, 5.0}), (dir / "a.png").string());
    }
    {
        VolumeRenderer renderer(test::runtime(), volume);
        const RgbImage first = renderer.render(tf, s, {10.0, 5.0});
        const RgbImage second = renderer.render(tf, s, {10.0, 5.0});
        EXPECT_EQ(first.data(), second.data());
        write_png(second, (dir / "b.png").string());
    }
    const std::string a = file_bytes(dir / "a.png"), b = file_bytes(dir / "b.png");
    ASSERT_GT(a.size(), 100u);
    EXPECT_EQ(a, b);
    // The PNG holds the 8-bit image; nothing else (no temp file) is left behind.
    const RgbImage back = read_image((dir / "a.png").string());
    EXPECT_EQ(back.width(), 64);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 2);
}

TEST(RenderTest, SizeFitsTheBoundingSphere) {
    const Volume volume = blob_volume();
    RenderSettings s;
    s.size = std::make_pair(100, 50);
    const ViewGeometry g = make_render_geometry(volume, {0.0, 0.0}, s);
    EXPECT_EQ(g.width, 100);
    EXPECT_EQ(g.height, 50);
    EXPECT_DOUBLE_EQ(g.ray_spacing * 50, 2 * g.radius);
    RenderSettings d;
    const ViewGeometry h = make_render_geometry(volume, {0.0, 0.0}, d);
    const ViewGeometry v = make_view_geometry(volume, {0.0, 0.0}, 1.0, 1.0);
    EXPECT_EQ(h.width, v.width);
    EXPECT_EQ(h.ray_spacing, v.ray_spacing);
}

}  // namespace
}  // namespace vh

namespace vh {
namespace {

// A per-slice opacity table (the heuristic's depth TF): the slab's central ray sees row min(k, rows-1) at slice k,
// so the pixel is 1 - prod_k (1 - a_k)^step over its samples, in both renderers.
TEST(RenderTest, PerSliceOpacityTableFollowsTheSliceIndex) {
    const Volume volume = test::constant_volume({2, 2, 60}, 5.0);
    RenderSettings settings = single_ray_settings(volume, 1.0);
    settings.tf_entries = 4;
    const ViewGeometry g = make_render_geometry(volume, {0.0, 0.0}, settings);
    TfTable table;
    table.entries = 4;
    table.rows = g.samples_per_ray / 2;  // later slices clamp to the last row
    table.row_kind = TfRows::PerSlice;
    for (int r = 0; r < table.rows; ++r)
        for (int i = 0; i < 4; ++i) table.alpha.push_back(i == 0 ? 0.001 * r : 0.0);  // constant volume: entry 0
    settings.opacity_table = table;
    const TransferFunction white = constant_tf(0.0, {1.0, 1.0, 1.0});
    double through = 1.0;
    for (int k = 0; k < g.samples_per_ray; ++k)
        if (g.inside_box(g.sample_position(4, 4, k))) through *= 1.0 - table.at(std::min(k, table.rows - 1), 0);
    const double expected = 1.0 - through;
    VolumeRenderer renderer(test::runtime(), volume);
    const RgbImage gpu = renderer.render(white, settings, {0.0, 0.0});
    const RgbImage cpu = cpu_render(volume, white, settings, {0.0, 0.0});
    ASSERT_GT(expected, 0.01);
    expect_pixel(gpu, 4, 4, {expected, expected, expected}, 2e-6, "OpenCL");
    expect_pixel(cpu, 4, 4, {expected, expected, expected}, 2e-6, "CPU");
    table.entries = 3;
    table.alpha.resize(static_cast<std::size_t>(table.rows) * 3);
    settings.opacity_table = table;
    EXPECT_THROW(renderer.render(white, settings, {0.0, 0.0}), UsageError);
}

}  // namespace
}  // namespace vh

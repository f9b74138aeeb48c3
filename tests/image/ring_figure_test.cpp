// Ring figure tests: on a synthetic sweep with known histograms, each cell shows the expected colour at the
// expected place (view i at angle yaw_i clockwise from the top, bins outward), plus the colour scale rules.
#include <cmath>

#include <gtest/gtest.h>

#include "image/color_map.hpp"
#include "image/ring_figure.hpp"

namespace vh {
namespace {

// Four views (yaw 0, 90, 180, 270) of four bins; view v, bin b has mean visibility (v + 1) * b / 16 and count
// 10^b, except view 2 bin 3, which is empty.
HistogramRun synthetic_run() {
    HistogramRun run;
    for (int v = 0; v < 4; ++v) {
        ViewHistogram h;
        h.view = {v * 90.0, 0.0};
        for (int b = 0; b < 4; ++b) {
            const bool empty = v == 2 && b == 3;
            h.count.push_back(empty ? 0 : static_cast<std::uint64_t>(std::pow(10.0, b)));
            h.visibility.push_back(empty ? 0.0 : (v + 1) * b / 16.0);
            h.visibility_sum.push_back(h.visibility.back() * static_cast<double>(h.count.back()));
        }
        run.views.push_back(h);
    }
    return run;
}

void expect_color(const RgbImage& image, double x, double y, Rgb expected, const std::string& what) {
    const Rgb p = image.at(static_cast<int>(x), static_cast<int>(y));
    EXPECT_NEAR(p.r, expected.r, 1e-6) << what;
    EXPECT_NEAR(p.g, expected.g, 1e-6) << what;
    EXPECT_NEAR(p.b, expected.b, 1e-6) << what;
}

TEST(RingFigureTest, CellsShowTheExpectedColoursAtTheExpectedPlaces) {
    const HistogramRun run = synthetic_run();
    for (VisibilityScale scale : {VisibilityScale::Log, VisibilityScale::Linear}) {
        RingFigureOptions options;
        options.size = 400;
        options.scale = scale;
        options.dataset = "synthetic";
        options.tf_name = "none";
        const RgbImage image = draw_ring_figure(run, RgbImage(), options);
        const RingLayout layout = make_ring_layout(options, run);
        ASSERT_EQ(image.height(), 400);
        const double width = (layout.outer_radius - layout.inner_radius) / 4;
        const CellColorScale cs = make_cell_color_scale(run, scale);
        EXPECT_DOUBLE_EQ(cs.max_visibility, 4 * 3 / 16.0);
        EXPECT_EQ(cs.max_count, 1000u);
        for (int v = 0; v < 4; ++v)
            for (int b = 0; b < 4; ++b) {
                // Independent of cell_center: view v points up, right, down, left; bin b at radius inner + (b+½)w.
                const double radius = layout.inner_radius + (b + 0.5) * width;
                const double dx[4] = {0, 1, 0, -1}, dy[4] = {-1, 0, 1, 0};
                const double x = layout.cx + dx[v] * radius, y = layout.cy + dy[v] * radius;
                const auto [cx, cy] = layout.cell_center(v, b);
                EXPECT_NEAR(cx, x, 1e-9);
                EXPECT_NEAR(cy, y, 1e-9);
                const Rgb expected = ring_cell_color(run.views[v].visibility[b], run.views[v].count[b], cs);
                expect_color(image, x, y, expected, "view " + std::to_string(v) + " bin " + std::to_string(b));
            }
        // The most visible cell (view 3, bin 3, the largest count) is pure green; zero visibility is pure red,
        // dimmed by its count; the empty cell is grey.
        const auto [gx, gy] = layout.cell_center(3, 3);
        expect_color(image, gx, gy, visibility_color(1.0), "most visible");
        EXPECT_GT(image.at(static_cast<int>(gx), static_cast<int>(gy)).g, 0.9f);
        EXPECT_LT(image.at(static_cast<int>(gx), static_cast<int>(gy)).r, 0.05f);
        const auto [rx, ry] = layout.cell_center(1, 0);
        expect_color(image, rx, ry, vh::scale(visibility_color(0.0), 0.25 + 0.75 * std::log(2.0) / std::log(1001.0)), "invisible");
        const auto [ex, ey] = layout.cell_center(2, 3);
        expect_color(image, ex, ey, ring_empty_color(), "empty");
    }
}

TEST(RingFigureTest, LogScaleLiftsSmallValues) {
    const CellColorScale log{1.0, 10, VisibilityScale::Log}, linear{1.0, 10, VisibilityScale::Linear};
    EXPECT_DOUBLE_EQ(visibility_level(1.0, log), 1.0);
    EXPECT_DOUBLE_EQ(visibility_level(0.0, log), 0.0);
    EXPECT_NEAR(visibility_level(0.01, log), std::log10(1 + 9.99) / 3, 1e-12);
    EXPECT_DOUBLE_EQ(visibility_level(0.25, linear), 0.25);
    EXPECT_GT(visibility_level(0.01, log), 10 * visibility_level(0.01, linear));
}

TEST(RingFigureTest, BrightnessFollowsTheCount) {
    const CellColorScale s{1.0, 1000, VisibilityScale::Linear};
    const Rgb dim = ring_cell_color(0.5, 1, s), bright = ring_cell_color(0.5, 1000, s);
    EXPECT_LT(dim.r + dim.g, bright.r + bright.g);
    EXPECT_EQ(bright, visibility_color(0.5));
}

TEST(RingFigureTest, PixelsMapBackToTheirCell) {
    RingFigureOptions options;
    options.size = 600;
    HistogramRun run;
    for (int v = 0; v < 72; ++v) {
        ViewHistogram h;
        h.view = {v * 5.0, 0.0};
        h.visibility.assign(32, 0.0);
        h.count.assign(32, 1);
        run.views.push_back(h);
    }
    const RingLayout layout = make_ring_layout(options, run);
    for (int v = 0; v < 72; v += 7)
        for (int b = 0; b < 32; b += 5) {
            const auto [x, y] = layout.cell_center(v, b);
            int view = -1, bin = -1;
            ASSERT_TRUE(layout.cell_at(x, y, view, bin));
            EXPECT_EQ(view, v);
            EXPECT_EQ(bin, b);
        }
    int view = 0, bin = 0;
    EXPECT_FALSE(layout.cell_at(layout.cx, layout.cy, view, bin));
    EXPECT_GT(layout.center_image_side(), 0);
    EXPECT_LE(layout.center_image_side() * std::sqrt(0.5), layout.inner_radius);
}

}  // namespace
}  // namespace vh

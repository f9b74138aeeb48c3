// Launches split into chunks give the one-launch result bit for bit, and the GPU configuration (8 x 8 work-groups,
// local atomics, VH_SHARED_LOCAL=1) gives the CPU configuration's histograms bit for bit on PoCL, on the shipped
// volumes; progress is reported after every chunk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>

#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "render/view_geometry.hpp"
#include "render/volume_renderer.hpp"
#include "support/cl_fixture.hpp"
#include "support/histogram_expect.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

const std::vector<std::string> kShipped = {"data/neghip.nhdr", "data/headsq_quarter.nhdr", "data/engine_crop.nhdr"};

const Volume& shipped(const std::string& relative) { return test::cached_volume(relative); }

// A TF with transparent, opaque and in-between stretches, so that runs, early termination and the fixed point all act.
TfTable varied_tf(int entries, int rows = 1, TfRows kind = TfRows::Single) {
    TfTable t;
    t.entries = entries;
    t.rows = rows;
    t.row_kind = kind;
    for (int r = 0; r < rows; ++r)
        for (int i = 0; i < entries; ++i) {
            const double x = (i + 0.5) / entries;
            t.alpha.push_back(x < 0.15 ? 0.0 : x > 0.8 ? 1.0 : std::min(1.0, 0.03 + 0.9 * x * x * (1.0 + 0.5 * r)));
        }
    return t;
}

void expect_same(const std::vector<ViewHistogram>& a, const std::vector<ViewHistogram>& b,
                 const std::string& what) {
    test::expect_same_histograms(a, b, what);
}

// Records what a computation reports.
struct Recorder : ProgressSink {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> seen;
    void advance(std::uint64_t done, std::uint64_t total) override { seen.emplace_back(done, total); }
};

struct Case {
    Interpolation interpolation;
    bool double_accumulation;
    double ert;
};

const Case kCases[] = {{Interpolation::Trilinear, true, 0.0},
                       {Interpolation::Nearest, true, 0.0},
                       {Interpolation::Trilinear, false, 0.0},
                       {Interpolation::Trilinear, true, 0.02}};

std::string describe(const std::string& path, const Case& c, const std::string& config) {
    return path + (c.interpolation == Interpolation::Nearest ? " nearest" : " trilinear") +
           (c.double_accumulation ? " double" : " float") + " ert " + std::to_string(c.ert) + " " + config;
}

TEST(ChunkedLaunch, RowAndViewChunksEqualOneLaunchBitForBit) {
    const std::vector<View> views = {{0, 0}, {37, 20}, {140, -55}, {250, 80}, {300, 5}};
    for (const std::string& path : kShipped) {
        const Volume& volume = shipped(path);
        for (const Case& c : kCases)
            for (const char* kind : {"CPU", "GPU"}) {
                HistogramSettings settings;
                settings.bins = 64;
                settings.ray_spacing = 1.5;
                settings.interpolation = c.interpolation;
                settings.ert = c.ert;
                KernelConfig whole = default_kernel_config(kind);
                whole.double_accumulation = c.double_accumulation;
                whole.chunk_samples = std::uint64_t{1} << 40;  // one launch
                KernelConfig rows = whole, in_views = whole;
                rows.chunk_samples = 1;  // one row of work-groups per chunk
                const ViewGeometry g = make_view_geometry(volume, views[0], settings.step, settings.ray_spacing);
                in_views.chunk_samples = 2 * static_cast<std::uint64_t>(g.width) * g.height * g.samples_per_ray;
                HistogramEngine one(test::runtime(), volume, whole);
                const TfTable tf = varied_tf(settings.tf_entries);
                const auto reference = one.compute(tf, settings, views);
                EXPECT_EQ(one.last_timing().launches, 1);
                HistogramEngine by_rows(one.device_volume(), rows), by_views(one.device_volume(), in_views);
                Recorder recorder;
                by_rows.set_progress(&recorder);
                expect_same(by_rows.compute(tf, settings, views), reference, describe(path, c, kind) + " rows");
                // The CPU packet kernel marches a taller tile per work-item than visibility.cl.
                const int granule =
                    visibility_row_granule(by_rows.config(), uses_packet_kernel(volume, by_rows.config()));
                const int per_view = (g.height + granule - 1) / granule;
                EXPECT_EQ(by_rows.last_timing().launches, per_view * static_cast<int>(views.size()));
                expect_same(by_views.compute(tf, settings, views), reference, describe(path, c, kind) + " views");
                EXPECT_EQ(by_views.last_timing().launches, 3);  // 2 + 2 + 1 views
                // Progress: 0 first, then rays after every chunk, rising to the total.
                const std::uint64_t total = static_cast<std::uint64_t>(g.width) * g.height * views.size();
                ASSERT_EQ(recorder.seen.size(), static_cast<std::size_t>(by_rows.last_timing().launches) + 1);
                EXPECT_EQ(recorder.seen.front(), std::make_pair(std::uint64_t{0}, total));
                EXPECT_EQ(recorder.seen.back(), std::make_pair(total, total));
                for (std::size_t i = 1; i < recorder.seen.size(); ++i)
                    EXPECT_GT(recorder.seen[i].first, recorder.seen[i - 1].first);
            }
    }
}

TEST(ChunkedLaunch, PerViewTransferFunctionRowsFollowTheirViewsAcrossChunks) {
    const Volume& volume = shipped("data/neghip.nhdr");
    HistogramSettings settings;
    settings.ray_spacing = 2.0;
    const std::vector<View> views = view_sweep(7, 15.0);
    const TfTable tf = varied_tf(settings.tf_entries, 7, TfRows::PerView);
    KernelConfig whole = default_kernel_config("CPU");
    whole.chunk_samples = std::uint64_t{1} << 40;
    KernelConfig chunked = whole;
    const ViewGeometry g = make_view_geometry(volume, views[0], settings.step, settings.ray_spacing);
    chunked.chunk_samples = 3 * static_cast<std::uint64_t>(g.width) * g.height * g.samples_per_ray;  // 3 views
    HistogramEngine one(test::runtime(), volume, whole);
    HistogramEngine split(one.device_volume(), chunked);
    const auto reference = one.compute(tf, settings, views);
    expect_same(split.compute(tf, settings, views), reference, "per-view rows");
    EXPECT_EQ(split.last_timing().launches, 3);
    EXPECT_NE(reference[0].visibility_sum, reference[1].visibility_sum);
}

TEST(GpuConfigOnPocl, HistogramsEqualTheCpuConfigurationBitForBit) {
    const std::vector<View> views = view_sweep(6, 25.0);
    for (const std::string& path : kShipped) {
        const Volume& volume = shipped(path);
        for (const Case& c : kCases) {
            HistogramSettings settings;
            settings.bins = 128;
            settings.ray_spacing = 1.0;
            settings.interpolation = c.interpolation;
            settings.ert = c.ert;
            KernelConfig cpu = default_kernel_config("CPU"), gpu = default_kernel_config("GPU");
            cpu.double_accumulation = gpu.double_accumulation = c.double_accumulation;
            HistogramEngine on_cpu(test::runtime(), volume, cpu);
            HistogramEngine on_gpu(on_cpu.device_volume(), gpu);
            ASSERT_EQ(on_gpu.config().group_width * on_gpu.config().group_height, 64);
            const TfTable tf = varied_tf(settings.tf_entries);
            const auto a = on_cpu.compute(tf, settings, views);
            const auto b = on_gpu.compute(tf, settings, views);
            expect_same(b, a, describe(path, c, "GPU vs CPU"));
            std::uint64_t samples = 0;
            for (auto n : a[0].count) samples += n;
            EXPECT_GT(samples, 0u);
            if (c.ert > 0) EXPECT_GT(a[1].terminated_rays, 0u);
        }
    }
}

TEST(GpuConfigOnPocl, EnginesTakeTheConfigurationTheEnvironmentForces) {
    const char* before = std::getenv(kKernelConfigVariable);
    const std::string saved = before ? before : "";
    const Volume& volume = shipped("data/neghip.nhdr");
    ::setenv(kKernelConfigVariable, "gpu", 1);
    HistogramEngine forced(test::runtime(), volume);
    EXPECT_EQ(forced.config().group_width, 8);
    EXPECT_EQ(forced.config().group_height, 8);
    EXPECT_EQ(forced.config().tile_width, 1);
    ::setenv(kKernelConfigVariable, "cpu", 1);
    HistogramEngine cpu(forced.device_volume());
    EXPECT_EQ(cpu.config().group_width, 1);
    EXPECT_EQ(cpu.config().tile_width, 8);
    if (before) ::setenv(kKernelConfigVariable, saved.c_str(), 1);
    else ::unsetenv(kKernelConfigVariable);
}

TEST(ChunkedLaunch, RenderedRowChunksEqualOneLaunch) {
    const Volume& volume = shipped("data/headsq_quarter.nhdr");
    const TransferFunction tf = ramp_transfer_function();
    RenderSettings settings;
    settings.size = std::make_pair(90, 77);  // rows not a multiple of the work-group side
    for (bool shading : {false, true}) {
        settings.shading = shading;
        KernelConfig whole = default_kernel_config("CPU");
        whole.chunk_samples = std::uint64_t{1} << 40;
        KernelConfig rows = whole;
        rows.chunk_samples = 1;
        const auto device_volume = upload_volume(test::runtime(), volume);
        VolumeRenderer one(device_volume, true, whole), split(device_volume, true, rows);
        Recorder recorder;
        split.set_progress(&recorder);
        const RgbImage a = one.render(tf, settings, {30, 10});
        const RgbImage b = split.render(tf, settings, {30, 10});
        ASSERT_EQ(a.width(), b.width());
        ASSERT_EQ(a.height(), 77);
        EXPECT_EQ(a.data(), b.data()) << "shading " << shading;
        // 77 rows in chunks of 8: 10 chunks, reported after each.
        ASSERT_EQ(recorder.seen.size(), 11u);
        EXPECT_EQ(recorder.seen[1], std::make_pair(std::uint64_t{8}, std::uint64_t{77}));
        EXPECT_EQ(recorder.seen.back(), std::make_pair(std::uint64_t{77}, std::uint64_t{77}));
        double sum = 0;
        for (float x : a.data()) sum += x;
        EXPECT_GT(sum, 0.0);
    }
}

}  // namespace
}  // namespace vh

// The C++ API against the engine it wraps: the same numbers, blocks equal to one launch, cancellation, errors.
#include <cstring>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"
#include "vishist/vishist.hpp"

namespace {

const std::string kNeghip = VISHIST_PROJECT_DIR "/data/neghip.nhdr";
const std::string kNeghipTf = VISHIST_PROJECT_DIR "/data/neghip.tf.json";

TEST(Api, SessionHistogramEqualsTheEngine) {
    vishist::Session session(vishist::Volume::load(kNeghip));
    const auto tf = vishist::TransferFunction::load(kNeghipTf);
    vishist::HistogramSettings settings;
    settings.bins = 40;
    const auto views = vishist::view_sweep(5, 12.0);
    const vishist::HistogramResult r = session.histogram(tf, views, settings);

    const vh::Volume volume = vh::read_volume(kNeghip);
    vh::HistogramEngine engine(vh::test::runtime(), volume);
    vh::HistogramSettings s;
    s.bins = 40;
    const auto [lo, hi] = engine.value_range(s);
    const auto expected = engine.compute(vh::sample_table(vh::read_transfer_function(kNeghipTf), 256, lo, hi), s,
                                         vh::view_sweep(5, 12.0));
    ASSERT_EQ(r.views.size(), expected.size());
    for (std::size_t v = 0; v < expected.size(); ++v) {
        EXPECT_EQ(r.views[v].visibility_sum, expected[v].visibility_sum);
        EXPECT_EQ(r.views[v].count, expected[v].count);
        EXPECT_EQ(r.views[v].ray_opacity_sum, expected[v].ray_opacity_sum);
    }
    EXPECT_EQ(r.range, std::make_pair(lo, hi));
}

TEST(Api, ProgressBlocksAndCancellation) {
    vishist::Session session(vishist::Volume::load(kNeghip));
    const auto tf = vishist::TransferFunction::ramp();
    const auto views = vishist::view_sweep(20, 0.0);
    std::vector<std::uint64_t> seen;
    const auto blocks = session.histogram(tf, views, {}, [&](std::uint64_t done, std::uint64_t total) {
        EXPECT_EQ(total, 20u);
        seen.push_back(done);
        return true;
    });
    EXPECT_EQ(seen, (std::vector<std::uint64_t>{8, 16, 20}));
    const auto one = session.histogram(tf, views, {});
    for (std::size_t v = 0; v < views.size(); ++v) EXPECT_EQ(blocks.views[v].visibility_sum, one.views[v].visibility_sum);
    EXPECT_THROW(session.histogram(tf, views, {}, [](std::uint64_t done, std::uint64_t) { return done < 8; }),
                 vishist::Cancelled);
}

TEST(Api, RunCacheSweepWithinTheStatedBound) {
    vishist::Session session(vishist::Volume::load(kNeghip));
    vishist::HistogramSettings settings;
    const auto views = vishist::view_sweep(6, 20.0);
    const auto full = session.histogram(vishist::TransferFunction::ramp(), views, settings);
    settings.run_cache = true;
    const auto cached = session.histogram(vishist::TransferFunction::ramp(), views, settings);
    EXPECT_EQ(session.cached_views(), 6u);
    for (std::size_t v = 0; v < views.size(); ++v) {
        ASSERT_EQ(cached.views[v].count, full.views[v].count);
        for (std::size_t b = 0; b < full.views[v].visibility_sum.size(); ++b)
            EXPECT_NEAR(cached.views[v].visibility_sum[b], full.views[v].visibility_sum[b],
                        1e-12 * full.views[v].visibility_sum[b] + 2.0 * full.views[v].count[b] * 0x1.0p-43);
    }
}

TEST(Api, ErrorsCarryTheCliMessage) {
    try {
        vishist::Volume::load("/nonexistent/volume.nhdr");
        FAIL() << "no error";
    } catch (const vishist::Error& e) {
        std::string expected;
        try {
            vh::read_volume("/nonexistent/volume.nhdr");
        } catch (const vh::Error& inner) {
            expected = inner.what();
        }
        EXPECT_EQ(std::string(e.what()), expected);
        EXPECT_NE(std::string(e.what()).find("/nonexistent/volume.nhdr"), std::string::npos);
    }
    vishist::Session session(vishist::Volume::load(kNeghip));
    vishist::HistogramSettings bad;
    bad.bins = 0;
    EXPECT_THROW(session.histogram(vishist::TransferFunction::ramp(), {{0, 0}}, bad), vishist::Error);
    const std::uint8_t voxels[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    EXPECT_THROW(vishist::Volume::from_memory(voxels, {2, 2, 0}, vishist::VoxelType::UInt8), vishist::Error);
    const float nan_voxel[1] = {std::numeric_limits<float>::quiet_NaN()};
    EXPECT_THROW(vishist::Volume::from_memory(nan_voxel, {1, 1, 1}, vishist::VoxelType::Float32), vishist::Error);
}

TEST(Api, StridedVolumeEqualsTheCopy) {
    // A 3x2x2 volume stored with x and z swapped in memory: strides gather it into the x-fastest layout.
    std::uint16_t dense[2][2][3];   // [z][y][x]
    std::uint16_t swapped[3][2][2];  // [x][y][z]
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) dense[z][y][x] = swapped[x][y][z] = static_cast<std::uint16_t>(100 * x + 10 * y + z);
    const auto a = vishist::Volume::from_memory(dense, {3, 2, 2}, vishist::VoxelType::UInt16);
    const auto b = vishist::Volume::from_strided(swapped, {3, 2, 2}, {2 * 2 * 2, 2 * 2, 2}, vishist::VoxelType::UInt16);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof dense), 0);
    EXPECT_EQ(a.min_max(), std::make_pair(0.0, 211.0));
}

}  // namespace

namespace {

// Depth slabs and the adaptive march through the API (the plan's routes): the whole-volume numbers bit for bit, and
// the plan that ran recorded in the result and its JSON.
TEST(Api, SlabsAndTheAdaptiveMarchGiveTheSameHistogramsAndRecordThePlan) {
    vishist::Session session(vishist::Volume::load(kNeghip));
    const auto tf = vishist::TransferFunction::load(kNeghipTf);
    const auto views = vishist::view_sweep(3, 25.0);
    const vishist::HistogramResult whole = session.histogram(tf, views);
    vishist::HistogramSettings settings;
    settings.slabs = 3;
    settings.march = "adaptive";
    const vishist::HistogramResult slabs = session.histogram(tf, views, settings);
    settings.slabs = 1;
    const vishist::HistogramResult adaptive = session.histogram(tf, views, settings);
    for (std::size_t v = 0; v < views.size(); ++v)
        for (const vishist::HistogramResult* r : {&slabs, &adaptive}) {
            EXPECT_EQ(r->views[v].visibility_sum, whole.views[v].visibility_sum);
            EXPECT_EQ(r->views[v].count, whole.views[v].count);
        }
    const auto plan_of = [](const vishist::HistogramResult& r) { return nlohmann::json::parse(r.plan); };
    EXPECT_EQ(plan_of(whole)["path"]["choice"], "engine");
    EXPECT_EQ(plan_of(slabs)["path"]["choice"], "slabs");
    EXPECT_EQ(plan_of(slabs)["slabs"]["choice"], "3");
    EXPECT_EQ(plan_of(adaptive)["march"]["choice"], "adaptive");
    EXPECT_EQ(nlohmann::json::parse(slabs.to_json())["settings"]["plan"], plan_of(slabs));
}

}  // namespace

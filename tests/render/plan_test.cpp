// The histogram plan (render/plan.hpp): each request's path, kernel, march and slabs, the reasons agreeing with the
// rules the launches apply, and the plan's record.
#include <gtest/gtest.h>

#include "io/volume_reader.hpp"
#include "render/plan.hpp"
#include "support/cl_fixture.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

const Volume& neghip() {
    static const Volume volume = read_volume((test::project_dir() / "data" / "neghip.nhdr").string());
    return volume;
}

HistogramPlan plan_of(const HistogramSettings& settings, std::size_t tfs = 1, bool progress = false,
                      bool split = false) {
    HistogramRequest r;
    r.volume = &neghip();
    r.runtime = &test::runtime();
    r.settings = settings;
    r.views = 4;
    r.tfs = tfs;
    r.progress = progress;
    r.split_slabs = split;
    return plan_histogram(r);
}

TEST(HistogramPlan, TheKernelIsTheOneTheLaunchRuns) {
    for (const Precision precision : {Precision::Double, Precision::Float})
        for (const March march : {March::Full, March::Adaptive}) {
            HistogramSettings s;
            s.precision = precision;
            s.march = march;
            const HistogramPlan plan = plan_of(s);
            EXPECT_EQ(plan.route, HistogramPlan::Route::Engine);
            EXPECT_EQ(plan.config.adaptive_march, march == March::Adaptive);
            EXPECT_EQ(plan.config.double_accumulation,
                      precision == Precision::Double && test::runtime().info().fp64);
            EXPECT_EQ(plan.kernel.choice == "packet", uses_packet_kernel(neghip(), plan.config))
                << plan.kernel.reason;
            EXPECT_EQ(plan.march.choice, march == March::Adaptive ? "adaptive" : "full");
            EXPECT_FALSE(plan.kernel.reason.empty());
        }
    // The GPU configuration marches in visibility.cl whatever the precision.
    KernelConfig gpu = default_kernel_config("GPU");
    EXPECT_FALSE(uses_packet_kernel(neghip(), gpu));
}

TEST(HistogramPlan, SlabsAndTheSlabSplitAreRoutes) {
    HistogramSettings s;
    s.slabs = 3;
    const HistogramPlan slabs = plan_of(s);
    EXPECT_EQ(slabs.route, HistogramPlan::Route::Slabs);
    EXPECT_EQ(slabs.slabs, 3);
    EXPECT_EQ(slabs.slab_choice.reason, "--slabs 3");
    s.slabs = 0;  // chosen from the device's memory: neghip fits
    const HistogramPlan fits = plan_of(s);
    EXPECT_EQ(fits.route, HistogramPlan::Route::Engine);
    EXPECT_EQ(fits.slabs, 1);
    EXPECT_NE(fits.slab_choice.reason.find("the volume fits the device"), std::string::npos);
    s.slabs = 2;
    EXPECT_EQ(plan_of(s, 1, false, true).route, HistogramPlan::Route::SlabSplit);
}

TEST(HistogramPlan, TheRunCacheRunsWhereItFitsElseTheEngineSaysWhy) {
    HistogramSettings s;
    s.run_cache = true;
    const HistogramPlan one = plan_of(s);
    ASSERT_EQ(one.route, HistogramPlan::Route::RunCache) << one.path.reason;
    EXPECT_EQ(one.kernel.choice, "single TF");
    EXPECT_EQ(plan_of(s, 60).kernel.choice, "population");
    s.ert = 0.05;
    const HistogramPlan ert = plan_of(s);
    EXPECT_EQ(ert.route, HistogramPlan::Route::Engine);
    EXPECT_NE(ert.path.reason.find("early ray termination"), std::string::npos) << ert.path.reason;
    s.ert = 0.0;
    s.precision = Precision::Float;
    EXPECT_EQ(plan_of(s).route, HistogramPlan::Route::Engine);
    s.precision = Precision::Double;
    s.slabs = 2;
    EXPECT_EQ(plan_of(s).route, HistogramPlan::Route::Slabs);  // the run cache holds a whole volume's rays
    std::string why;
    HistogramSettings wide;
    wide.bins = 65535;
    EXPECT_FALSE(run_cache_fits(test::runtime().info(), plan_of(wide).config, wide, &why));
    EXPECT_NE(why.find("65536"), std::string::npos) << why;
}

TEST(HistogramPlan, ProgressBlocksAndTheRecord) {
    EXPECT_EQ(plan_of({}).views_per_block, 0u);
    EXPECT_EQ(plan_of({}, 1, true).views_per_block, 8u);
    const nlohmann::json doc = plan_of({}).to_json();
    for (const char* key : {"path", "kernel", "march", "accumulation", "slabs", "chunking"}) {
        ASSERT_TRUE(doc.contains(key)) << key;
        EXPECT_TRUE(doc[key]["choice"].is_string() && !doc[key]["choice"].get<std::string>().empty()) << key;
        EXPECT_TRUE(doc[key]["reason"].is_string() && !doc[key]["reason"].get<std::string>().empty()) << key;
    }
}

TEST(HistogramPlan, SumsOnlyFromTheConfiguredShareOfClearBricks) {
    KernelConfig config;
    config.sums_only_min_clear = 0.4;
    EXPECT_EQ(sums_only_choice(config, 0.4).choice, "sums-only");
    EXPECT_EQ(sums_only_choice(config, 0.39).choice, "full");
    EXPECT_NE(sums_only_choice(config, 0.39).reason.find("39% of the bricks"), std::string::npos);
}

}  // namespace
}  // namespace vh

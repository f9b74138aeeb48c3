// Where ClRuntime's programs come from (cl/program_build_policy.hpp): the program binary cache and a child process
// give the same histograms, bit for bit, as a build in this process; a corrupt entry, another key or a failing child
// falls back to building here.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>

#include "cl/cl_error.hpp"
#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "cl/program_build_child.hpp"
#include "render/histogram_engine.hpp"
#include "support/histogram_expect.hpp"
#include "support/test_support.hpp"
#include "tf/transfer_function.hpp"

namespace vh {
namespace {

struct BuildRun {
    std::vector<ViewHistogram> histograms;
    ProgramBuildCounts counts;
};

// Two views of neghip on a fresh runtime (so nothing comes from another test's programs) with `policy`.
BuildRun histograms_with(const ProgramBuildPolicy& policy) {
    ClRuntime runtime;
    runtime.set_build_policy(policy);
    const Volume& volume = test::cached_volume("data/neghip.nhdr");
    const TransferFunction tf = read_transfer_function((test::project_dir() / "data/neghip.tf.json").string());
    HistogramSettings settings;
    settings.step = 2.0;
    settings.ray_spacing = 2.0;
    HistogramEngine engine(runtime, volume);
    const auto [lo, hi] = engine.value_range(settings);
    return {engine.compute(sample_table(tf, settings.tf_entries, lo, hi), settings, view_sweep(2, 20.0)),
            runtime.build_counts()};
}

void expect_same(const std::vector<ViewHistogram>& a, const std::vector<ViewHistogram>& b) {
    test::expect_same_histograms(a, b, "");
}

const std::vector<ViewHistogram>& reference() {
    static const BuildRun run = histograms_with(in_process_build_policy());
    return run.histograms;
}

std::vector<std::filesystem::path> cache_entries(const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> out;
    if (!std::filesystem::exists(dir)) return out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".bin") out.push_back(e.path());
    return out;
}

ProgramBuildPolicy child_policy(const std::filesystem::path& cache) {
    ProgramBuildPolicy policy;
    policy.cache_dir = cache;
    policy.child_executable = test::vishist_binary().string();
    return policy;
}

std::string script(const std::string& tag, const std::string& body) {
    const auto path = test::temp_dir(tag) / "child.sh";
    test::write_file(path, "#!/bin/sh\n" + body + "\n");
    ::chmod(path.c_str(), 0755);
    return path.string();
}

TEST(ProgramBuild, TheLibraryBuildsInThisProcessAndWritesNoFiles) {
    const BuildRun run = histograms_with(in_process_build_policy());
    EXPECT_GT(run.counts.in_process, 0);
    EXPECT_EQ(run.counts.from_cache, 0);
    EXPECT_EQ(run.counts.from_child, 0);
    EXPECT_GT(run.histograms.front().count.size(), 0u);
}

TEST(ProgramBuild, AChildsBuildAndTheCacheGiveTheSameHistograms) {
    ASSERT_TRUE(std::filesystem::exists(test::vishist_binary())) << "build the vishist target first";
    const auto cache = test::temp_dir("program-build-child") / "cache";
    const BuildRun cold = histograms_with(child_policy(cache));
    EXPECT_GT(cold.counts.from_child, 0);
    EXPECT_EQ(cold.counts.in_process, 0);
    EXPECT_EQ(cold.counts.from_cache, 0);
    EXPECT_EQ(cache_entries(cache).size(), static_cast<std::size_t>(cold.counts.from_child));
    expect_same(cold.histograms, reference());

    ProgramBuildPolicy cache_only;  // warm: every program from the cache, no child, no compiler
    cache_only.cache_dir = cache;
    const BuildRun warm = histograms_with(cache_only);
    EXPECT_EQ(warm.counts.from_cache, cold.counts.from_child);
    EXPECT_EQ(warm.counts.in_process, 0);
    expect_same(warm.histograms, reference());
}

TEST(ProgramBuild, ACorruptOrTruncatedEntryIsRebuiltNotUsed) {
    const auto cache = test::temp_dir("program-build-corrupt") / "cache";
    const BuildRun fill = histograms_with(child_policy(cache));
    const auto entries = cache_entries(cache);
    ASSERT_FALSE(entries.empty());
    for (const auto& entry : entries) std::filesystem::resize_file(entry, std::filesystem::file_size(entry) / 2);
    ProgramBuildPolicy cache_only;
    cache_only.cache_dir = cache;
    const BuildRun rebuilt = histograms_with(cache_only);
    EXPECT_EQ(rebuilt.counts.from_cache, 0);
    EXPECT_EQ(rebuilt.counts.in_process, fill.counts.from_child);
    expect_same(rebuilt.histograms, reference());
    // The child replaces the removed entries with whole ones.
    const BuildRun refill = histograms_with(child_policy(cache));
    EXPECT_EQ(refill.counts.from_child, fill.counts.from_child);
    const BuildRun warm = histograms_with(cache_only);
    EXPECT_EQ(warm.counts.from_cache, fill.counts.from_child);
    expect_same(warm.histograms, reference());
}

TEST(ProgramBuild, OtherBuildOptionsMissTheCache) {
    const auto cache = test::temp_dir("program-build-options") / "cache";
    const Volume& volume = test::cached_volume("data/neghip.nhdr");
    const std::string options = sampling_build_options(volume, Interpolation::Trilinear, false);
    {
        ClRuntime runtime;
        runtime.set_build_policy(child_policy(cache));
        runtime.program("brick_grid.cl", options);
        EXPECT_EQ(runtime.build_counts().from_child, 1);
    }
    ClRuntime runtime;
    ProgramBuildPolicy cache_only;
    cache_only.cache_dir = cache;
    runtime.set_build_policy(cache_only);
    runtime.program("brick_grid.cl", options);
    EXPECT_EQ(runtime.build_counts().from_cache, 1);
    runtime.program("brick_grid.cl", options + " -DVH_CACHE_TEST_OTHER_KEY=1");
    EXPECT_EQ(runtime.build_counts().from_cache, 1);
    EXPECT_EQ(runtime.build_counts().in_process, 1);
}

TEST(ProgramBuild, AFailingChildFallsBackToTheBuildHere) {
    const std::vector<std::pair<std::string, std::string>> children = {
        {"fails", "/bin/false"},
        {"missing", (test::temp_dir("program-build-missing") / "no-such-executable").string()},
        {"killed", script("program-build-killed", "kill -9 $$")},
        {"garbage", script("program-build-garbage", "echo 'not a program binary'")},
    };
    for (const auto& [what, executable] : children) {
        ProgramBuildPolicy policy;
        policy.cache_dir = test::temp_dir("program-build-fallback") / "cache";
        policy.child_executable = executable;
        const BuildRun run = histograms_with(policy);
        EXPECT_EQ(run.counts.from_child, 0) << what;
        EXPECT_EQ(run.counts.from_cache, 0) << what;
        EXPECT_GT(run.counts.in_process, 0) << what;
        EXPECT_TRUE(cache_entries(*policy.cache_dir).empty()) << what << ": only a child's binary is stored";
        expect_same(run.histograms, reference());
    }
}

TEST(ProgramBuild, ABuildErrorStillCarriesTheBuildLog) {
    ClRuntime runtime;
    runtime.set_build_policy(child_policy(test::temp_dir("program-build-error") / "cache"));
    try {
        runtime.program("brick_grid.cl", "-DVOXEL_T=no_such_type");
        FAIL() << "the build should fail";
    } catch (const ClError& e) {
        EXPECT_NE(std::string(e.what()).find("build log"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("no_such_type"), std::string::npos) << e.what();
    }
    EXPECT_EQ(runtime.build_counts().from_child, 0);
}

TEST(ProgramBuildChild, WritesABinaryTheDriverAccepts) {
    ClRuntime runtime;
    const Volume& volume = test::cached_volume("data/neghip.nhdr");
    const std::string options = sampling_build_options(volume, Interpolation::Trilinear, false);
    const std::string source = inline_kernel_includes(kernel_source("brick_grid.cl"), kernel_source);
    const auto binary = build_program_in_child(test::vishist_binary().string(), runtime.description(), options,
                                               pocl_binary_specializations("brick_grid.cl"), source);
    ASSERT_TRUE(binary.has_value());
    EXPECT_GT(binary->size(), 1000u);
    const auto program = program_from_binary(runtime, *binary, options);
    ASSERT_TRUE(program.has_value());
    EXPECT_NO_THROW(cl::Kernel(*program, "brick_min_max"));
    // The binary carries the specialized work-group functions (the command then launches them without a compiler),
    // and only when asked for. (Each child gets an empty PoCL cache: PoCL puts whatever its cache holds for the
    // program into the binary.)
    const char* old_pocl_cache = std::getenv("POCL_CACHE_DIR");
    const std::string saved = old_pocl_cache ? old_pocl_cache : "";
    ::setenv("POCL_CACHE_DIR", (test::temp_dir("program-build-pocl-generic")).c_str(), 1);
    const auto generic_only =
        build_program_in_child(test::vishist_binary().string(), runtime.description(), options, "", source);
    ::setenv("POCL_CACHE_DIR", (test::temp_dir("program-build-pocl-special")).c_str(), 1);
    const auto specialized = build_program_in_child(test::vishist_binary().string(), runtime.description(), options,
                                                    pocl_binary_specializations("brick_grid.cl"), source);
    old_pocl_cache ? ::setenv("POCL_CACHE_DIR", saved.c_str(), 1) : ::unsetenv("POCL_CACHE_DIR");
    ASSERT_TRUE(generic_only.has_value());
    ASSERT_TRUE(specialized.has_value());
    const std::string text(specialized->begin(), specialized->end());
    EXPECT_NE(text.find("brick_min_max/1-1-1-goffs0-smallgrid/"), std::string::npos);
    EXPECT_NE(text.find("brick_min_max/1-1-1-smallgrid/"), std::string::npos);
    const std::string generic(generic_only->begin(), generic_only->end());
    EXPECT_NE(generic.find("brick_min_max/0-0-0/"), std::string::npos);
    EXPECT_EQ(generic.find("goffs0"), std::string::npos);
    EXPECT_NE(pocl_binary_specializations("visibility.cl").find("64-1-1-goffs0"), std::string::npos);
    EXPECT_EQ(pocl_binary_specializations("visibility_packet.cl").find("64-1-1"), std::string::npos);
    // A source that does not compile: the child fails, nothing is returned.
    EXPECT_FALSE(build_program_in_child(test::vishist_binary().string(), runtime.description(), options, "",
                                        "__kernel void k() { undeclared(); }")
                     .has_value());
}

}  // namespace
}  // namespace vh

// The kernel #include inliner, the embedded kernel sources and program building on the test device.
#include <gtest/gtest.h>

#include <map>

#include "cl/cl_runtime.hpp"
#include "core/error.hpp"
#include "support/cl_fixture.hpp"

namespace vh {
namespace {

std::function<std::string(const std::string&)> files(std::map<std::string, std::string> texts) {
    return [texts](const std::string& name) {
        const auto it = texts.find(name);
        if (it == texts.end()) throw Error("no file " + name);
        return it->second;
    };
}

TEST(InlineKernelIncludes, ReplacesEachDirectiveWithTheFileText) {
    const auto lookup = files({{"a.h", "int a;"}, {"b.h", "int b;"}});
    EXPECT_EQ(inline_kernel_includes("x\n#include \"a.h\"\ny\n#include \"b.h\"\nz", lookup), "x\nint a;\ny\nint b;\nz");
    EXPECT_EQ(inline_kernel_includes("no includes here", lookup), "no includes here");
    // A system include is left alone.
    EXPECT_EQ(inline_kernel_includes("#include <stdio.h>", lookup), "#include <stdio.h>");
}

TEST(InlineKernelIncludes, InlinesNestedIncludesAndRepeatsAGuardedHeader) {
    const auto lookup = files({{"outer.h", "O(\n#include \"inner.h\"\n)"}, {"inner.h", "#ifndef I\n#define I\nI\n#endif"}});
    const std::string out = inline_kernel_includes("#include \"outer.h\"\n#include \"inner.h\"", lookup);
    EXPECT_EQ(out, "O(\n#ifndef I\n#define I\nI\n#endif\n)\n#ifndef I\n#define I\nI\n#endif");
}

TEST(InlineKernelIncludes, AnIncludeCycleIsAnErrorNotARunaway) {
    const auto lookup = files({{"self.h", "#include \"self.h\""}});
    EXPECT_THROW(inline_kernel_includes("#include \"self.h\"", lookup), Error);
}

TEST(InlineKernelIncludes, AMissingFileIsReported) {
    const auto lookup = files({});
    try {
        inline_kernel_includes("#include \"gone.h\"", lookup);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("gone.h"), std::string::npos) << e.what();
    }
}

TEST(InlineKernelIncludes, AnUnterminatedDirectiveIsKept) {
    EXPECT_EQ(inline_kernel_includes("#include \"open", files({})), "#include \"open");
}

TEST(KernelSource, EveryKernelIsEmbeddedWithItsHeaders) {
    for (const char* name : {"visibility.cl", "run_cache.cl", "population.cl", "volume_renderer.cl", "slice_counts.cl",
                             "vh_types.h", "vh_sampling.h", "vh_rays.h"})
        EXPECT_FALSE(kernel_source(name).empty()) << name;
    EXPECT_THROW(kernel_source("no_such_kernel.cl"), Error);
    // After inlining, no kernel has an include of our headers left.
    for (const char* name : {"visibility.cl", "run_cache.cl", "population.cl", "volume_renderer.cl", "slice_counts.cl"})
        EXPECT_EQ(inline_kernel_includes(kernel_source(name), kernel_source).find("#include \""), std::string::npos)
            << name;
}

TEST(ClRuntime, BuildErrorsCarryTheBuildLogAndTheErrorName) {
    ClRuntime& runtime = test::runtime();
    try {
        runtime.program("visibility.cl", "-DVOXEL_T=this_is_not_a_type");
        FAIL() << "the build succeeded";
    } catch (const ClError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("clBuildProgram(visibility.cl"), std::string::npos) << what;
        EXPECT_NE(what.find("CL_BUILD_PROGRAM_FAILURE"), std::string::npos) << what;
        EXPECT_NE(what.find(runtime.description()), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace vh

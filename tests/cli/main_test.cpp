// Tests of the entry point (src/cli/main.cpp): --version, a missing or unknown subcommand or option gives one error
// line and a non-zero exit, --help lists every subcommand and the environment, and a failing command exits 1.
#include <gtest/gtest.h>

#include <string>

#include "support/test_support.hpp"

namespace vh {
namespace {

bool one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

TEST(Main, VersionPrintsTheVersionAndExitsZero) {
    const test::CliRun r = test::run_vishist("--version", test::temp_dir("main-version"));
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.out, "vishist 0.1.0\n");
    EXPECT_EQ(r.err, "");
}

TEST(Main, HelpListsEverySubcommandAndTheEnvironment) {
    const test::CliRun r = test::run_vishist("--help", test::temp_dir("main-help"));
    EXPECT_EQ(r.status, 0);
    for (const char* command : {"devices", "histogram", "distance", "render", "sweep", "plot", "goal", "optimize",
                                "info", "tf"})
        EXPECT_NE(r.out.find(std::string("\n  ") + command), std::string::npos) << command << "\n" << r.out;
    EXPECT_NE(r.out.find("VISHIST_BUILD_CHILD"), std::string::npos);
    EXPECT_NE(r.out.find("VISHIST_PROGRAM_CACHE"), std::string::npos);
}

TEST(Main, UsageErrorsAreOneLineWithANonZeroExit) {
    for (const std::string args : {"", "--no-such-option", "histogram", "histogram data/neghip.nhdr --bins",
                                   "histogram data/neghip.nhdr --bins many"}) {
        const test::CliRun r = test::run_vishist(args, test::temp_dir("main-usage"));
        EXPECT_NE(r.status, 0) << args;
        EXPECT_EQ(r.err.rfind("vishist: error: ", 0), 0u) << args << "\n" << r.err;
        EXPECT_TRUE(one_line(r.err)) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("(see --help)"), std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(r.out, "") << args;
    }
}

TEST(Main, AFailingCommandExitsOneWithItsMessage) {
    const auto dir = test::temp_dir("main-fail");
    const test::CliRun r = test::run_vishist("info " + (dir / "missing.nhdr").string(), dir);
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err.rfind("vishist: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find((dir / "missing.nhdr").string()), std::string::npos) << r.err;
    EXPECT_TRUE(one_line(r.err)) << r.err;
}

}  // namespace
}  // namespace vh

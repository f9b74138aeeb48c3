// Options shared by the subcommands (src/cli/cli_common.cpp): a view angle that is NaN or infinite is refused by
// every command that takes one, with one line naming the option, a non-zero exit and no output.
#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace vh {
namespace {

namespace fs = std::filesystem;

TEST(CliCommon, ViewAnglesMustBeFinite) {
    const std::string vol = "data/neghip.nhdr --ray-spacing 4";
    const struct {
        std::string command, output;
    } commands[] = {{"histogram " + vol + " --bins 8 --json", "h.json"},
                    {"render data/neghip.nhdr --size 16 16 -o", "r.png"},
                    {"sweep " + vol + " --views 2 --figure-size 200 -o", "s.png"},
                    {"optimize " + vol + " --method heuristic --interval 0.4 0.6 --scale 2 -o", "o.json"}};
    for (const auto& c : commands) {
        for (const std::string option : {"--yaw", "--pitch"}) {
            for (const std::string value : {"nan", "inf", "-inf"}) {
                const auto dir = test::temp_dir("cli-finite");
                const std::string args = c.command + " " + (dir / c.output).string() + " " + option + " " + value;
                const test::CliRun r = test::run_vishist(args, dir);
                EXPECT_NE(r.status, 0) << args;
                EXPECT_NE(r.err.find("vishist: error: " + option + ": Value " + value + " is not a finite number"),
                          std::string::npos)
                    << args << "\n" << r.err;
                EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": one line\n" << r.err;
                EXPECT_FALSE(fs::exists(dir / c.output)) << args;
            }
        }
    }
    // Finite angles still pass, negative and beyond 360 included.
    const auto dir = test::temp_dir("cli-finite-ok");
    const test::CliRun ok =
        test::run_vishist("histogram " + vol + " --bins 8 --yaw -400.5 --pitch 1e3 --json " + (dir / "h.json").string(), dir);
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_TRUE(fs::exists(dir / "h.json"));
}

}  // namespace
}  // namespace vh

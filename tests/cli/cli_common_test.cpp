// Options shared by the subcommands (src/cli/cli_common.cpp): a view angle that is NaN or infinite is refused by
// every command that takes one, with one line naming the option, a non-zero exit and no output.
#include <sstream>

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

// A raw volume's bad --type, a --slabs beyond the volume's layers and bad gradient-search options: the error line
// alone, naming the option (the --type message did not; the slab run printed its "in N depth slabs" line, and
// optimize its "gradient on ..." line, before refusing).
TEST(CliCommon, BadOptionsGiveTheErrorLineAlone) {
    const struct {
        std::string args, message;
    } cases[] = {{"histogram data/neghip.raw --dims 66 66 66 --type int64 --json ", "vishist: error: --type: unsupported voxel type 'int64'"},
                 {"histogram data/neghip.nhdr --slabs 1000 --json ", "vishist: error: --slabs must be between 1 and the volume's 66 z layers"},
                 {"optimize data/neghip.nhdr --method gradient --interval 0.4 0.6 --scale 2 --max-evaluations -5 -o ",
                  "vishist: error: --max-evaluations must be at least"},
                 {"optimize data/neghip.nhdr --method gradient --interval 0.4 0.6 --scale 2 --control-points 0 -o ",
                  "vishist: error: --control-points must be in 2..256"}};
    for (const auto& c : cases) {
        const auto dir = test::temp_dir("cli-one-line");
        const test::CliRun r = test::run_vishist(c.args + (dir / "h.json").string(), dir);
        EXPECT_EQ(r.status, 1) << c.args << "\n" << r.err;
        std::string lines;  // stderr without the device line
        std::istringstream in(r.err);
        for (std::string line; std::getline(in, line);)
            if (line.rfind("vishist: device ", 0) != 0) lines += line + "\n";
        EXPECT_EQ(lines.rfind(c.message, 0), 0u) << c.args << "\n" << r.err;
        EXPECT_EQ(lines.find('\n'), lines.size() - 1) << c.args << ": one line\n" << r.err;
        EXPECT_FALSE(fs::exists(dir / "h.json"));
    }
}

// --help shows every default: also those of options held in a vector, which CLI11 cannot show (raw --spacing,
// optimize --outside-factor: their help said nothing of 1 1 1 and 0 2).
TEST(CliCommon, HelpShowsTheDefaultsOfVectorOptions) {
    const auto dir = test::temp_dir("cli-help");
    for (const std::string command : {"histogram", "sweep", "render", "optimize", "info"}) {
        const test::CliRun r = test::run_vishist(command + " --help", dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("Raw volumes: sx sy sz (default 1 1 1)"), std::string::npos) << command << "\n" << r.out;
    }
    const test::CliRun r = test::run_vishist("optimize --help", dir);
    EXPECT_NE(r.out.find("outside the goal interval (default 0 2)"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace vh

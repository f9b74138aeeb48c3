// `vishist histogram --slabs K` and the slab count chosen from a forced small device limit: the same bytes as the
// whole-volume run.
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "support/test_support.hpp"

namespace vh {
namespace {


int run(const std::string& env, const std::string& args, const std::filesystem::path& dir) {
    const std::string command = "cd '" + test::project_dir().string() + "' && " + env + " '" VISHIST_BINARY "' " + args +
                                " > '" + (dir / "stdout.txt").string() + "' 2> '" + (dir / "stderr.txt").string() + "'";
    return std::system(command.c_str());
}

TEST(SlabsCli, SlabRunsWriteTheWholeVolumesBytes) {
    const auto dir = test::temp_dir("slabs-cli");
    const std::string args = "histogram data/engine_crop.nhdr --views 4 --pitch 35 --bins 32 --ray-spacing 2 --csv ";
    ASSERT_EQ(run("", args + "'" + (dir / "one.csv").string() + "' --slabs 1", dir), 0) << test::read_file(dir / "stderr.txt");
    const std::string one = test::read_file(dir / "one.csv");
    ASSERT_GT(one.size(), 1000u);
    for (int k : {2, 3, 5}) {
        const auto csv = dir / ("k" + std::to_string(k) + ".csv");
        ASSERT_EQ(run("", args + "'" + csv.string() + "' --slabs " + std::to_string(k), dir), 0)
            << test::read_file(dir / "stderr.txt");
        EXPECT_EQ(test::read_file(csv), one) << "--slabs " << k;
        EXPECT_NE(test::read_file(dir / "stderr.txt").find(std::to_string(k) + " depth slabs"), std::string::npos);
    }
    // A device limit below the volume's size: --slabs 0 picks slabs from the device's memory.
    const auto limited = dir / "limited.csv";
    ASSERT_EQ(run("VISHIST_DEVICE_MEMORY_LIMIT=200K", args + "'" + limited.string() + "' --slabs 0", dir), 0)
        << test::read_file(dir / "stderr.txt");
    EXPECT_NE(test::read_file(dir / "stderr.txt").find("depth slabs"), std::string::npos);
    EXPECT_EQ(test::read_file(limited), one);
    // Without slabs (the default) the same limit is an error naming the volume.
    EXPECT_NE(run("VISHIST_DEVICE_MEMORY_LIMIT=200K", args + "'" + limited.string() + "'", dir), 0);
    EXPECT_EQ(run("", args + "'" + limited.string() + "' --slabs 100000", dir) == 0, false);
    EXPECT_NE(test::read_file(dir / "stderr.txt").find("--slabs"), std::string::npos);
}

}  // namespace
}  // namespace vh

// `vishist histogram --slabs K` and the slab count chosen from a forced small device limit: the same bytes as the
// whole-volume run; `--march adaptive` over slabs: the same bytes, fewer samples read.
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

// The slab march over each slab's brick grid (--march adaptive) writes the full slab march's bytes, and its timing
// says it read fewer samples than it counted (the TF's air is clear); the full march reads every one.
TEST(SlabsCli, TheAdaptiveSlabMarchWritesTheFullMarchsBytesAndReadsFewerSamples) {
    const auto dir = test::temp_dir("slabs-adaptive-cli");
    const std::string args = "histogram data/engine_crop.nhdr --tf data/neghip.tf.json --views 3 --pitch 35 --bins 32 "
                             "--ray-spacing 2 --slabs 3 --march ";
    std::map<std::string, nlohmann::json> timing;
    for (const std::string march : {"full", "adaptive"}) {
        const auto out = dir / march;
        ASSERT_EQ(run("", args + march + " --csv '" + out.string() + ".csv' --json '" + out.string() + ".json'", dir), 0)
            << test::read_file(dir / "stderr.txt");
        timing[march] = nlohmann::json::parse(test::read_file(out.string() + ".json"))["timing_ms"];
    }
    EXPECT_EQ(test::read_file(dir / "adaptive.csv"), test::read_file(dir / "full.csv"));
    EXPECT_GT(test::read_file(dir / "full.csv").size(), 1000u);
    const double samples = timing["full"]["samples"].get<double>();
    EXPECT_GT(samples, 0.0);
    EXPECT_EQ(timing["full"]["samples_sampled"].get<double>(), samples);
    EXPECT_EQ(timing["adaptive"]["samples"].get<double>(), samples);
    EXPECT_LT(timing["adaptive"]["samples_sampled"].get<double>(), samples);
    EXPECT_EQ(timing["adaptive"]["samples_composited"].get<double>(), timing["full"]["samples_composited"].get<double>());
}

}  // namespace
}  // namespace vh

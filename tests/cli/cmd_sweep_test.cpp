// CLI tests of the picture commands: the sweep JSON equals V separate `histogram` runs, and render/sweep/plot write
// deterministic PNGs. They run the built `vishist` next to the tests directory.
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace vh {
namespace {

std::filesystem::path vishist_binary() {
    return std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "vishist";
}

int run(const std::string& args) {
    const std::string command = "cd '" + test::project_dir().string() + "' && '" + vishist_binary().string() + "' " + args;
    return std::system(command.c_str());
}

nlohmann::json read_json(const std::filesystem::path& path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

std::string file_bytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const std::string kVolume = "data/neghip.nhdr --tf data/neghip.tf.json --step 2 --ray-spacing 2";

TEST(PictureCliTest, SweepJsonEqualsSeparateHistogramRuns) {
    ASSERT_TRUE(std::filesystem::exists(vishist_binary())) << vishist_binary();
    const auto dir = test::temp_dir("sweep-cli");
    const int views = 8;
    ASSERT_EQ(run("sweep " + kVolume + " --views 8 --pitch 15 -o " + (dir / "s.png").string() + " --json " +
                  (dir / "s.json").string()),
              0);
    const nlohmann::json sweep = read_json(dir / "s.json");
    ASSERT_EQ(sweep["views"].size(), static_cast<std::size_t>(views));
    EXPECT_GT(sweep["timing_ms"]["histograms_per_second"].get<double>(), 0.0);
    for (int i = 0; i < views; ++i) {
        const auto path = dir / ("h" + std::to_string(i) + ".json");
        ASSERT_EQ(run("histogram " + kVolume + " --yaw " + std::to_string(i * 360 / views) + " --pitch 15 --json " +
                      path.string()),
                  0);
        const nlohmann::json single = read_json(path);
        EXPECT_EQ(single["settings"], sweep["settings"]);
        EXPECT_EQ(single["volume"], sweep["volume"]);
        const nlohmann::json& a = sweep["views"][i];
        const nlohmann::json& b = single["views"][0];
        for (const char* key : {"yaw", "pitch", "visibility", "visibility_sum", "count", "ray_opacity_sum"})
            EXPECT_EQ(a[key], b[key]) << "view " << i << " " << key;
    }
}

TEST(PictureCliTest, PicturesAreWrittenAndDeterministic) {
    const auto dir = test::temp_dir("picture-cli");
    for (const char* name : {"a.png", "b.png"})
        ASSERT_EQ(run("render " + kVolume + " --yaw 30 --pitch 20 --shading --size 96 80 -o " + (dir / name).string()), 0);
    EXPECT_EQ(file_bytes(dir / "a.png"), file_bytes(dir / "b.png"));
    EXPECT_GT(file_bytes(dir / "a.png").size(), 500u);

    ASSERT_EQ(run("sweep " + kVolume + " --views 6 --figure-size 400 -o " + (dir / "s1.png").string() + " --json " +
                  (dir / "s.json").string()),
              0);
    ASSERT_EQ(run("sweep " + kVolume + " --views 6 --figure-size 400 -o " + (dir / "s2.png").string()), 0);
    EXPECT_EQ(file_bytes(dir / "s1.png"), file_bytes(dir / "s2.png"));

    ASSERT_EQ(run("plot histograms " + (dir / "s.json").string() + " " + (dir / "s.json").string() +
                  " --labels one,two --view 1 --log --interval 0.5 0.8 --style line -o " + (dir / "p.png").string()),
              0);
    EXPECT_TRUE(std::filesystem::exists(dir / "p.png"));
    ASSERT_EQ(run("plot tf data/neghip.tf.json --volume data/neghip.nhdr -o " + (dir / "t.png").string()), 0);
    EXPECT_TRUE(std::filesystem::exists(dir / "t.png"));
    // Bad input: one error line and a non-zero exit, no file.
    EXPECT_NE(run("plot histograms " + (dir / "s.json").string() + " --view 99 -o " + (dir / "x.png").string() +
                  " 2>/dev/null"),
              0);
    EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

}  // namespace
}  // namespace vh

// The histogram command end to end: JSON keys, CSV, bad input (one line naming the file, non-zero exit, no output).
#include <sys/wait.h>

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace vh {
namespace {

std::filesystem::path binary() {
    return std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path() / "vishist";
}

struct Result {
    int status;
    std::string err;
};

Result run(const std::string& args, const std::filesystem::path& dir) {
    const auto err_path = dir / "stderr.txt";
    const std::string command = "cd '" + test::project_dir().string() + "' && '" + binary().string() + "' " + args +
                                " > '" + (dir / "stdout.txt").string() + "' 2> '" + err_path.string() + "'";
    const int status = std::system(command.c_str());
    std::ifstream in(err_path);
    return {status, std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())};
}

TEST(HistogramCli, WritesTheDocumentedJsonAndCsv) {
    const auto dir = test::temp_dir("hist-cli");
    const auto json_path = dir / "h.json", csv_path = dir / "h.csv";
    const Result r = run("histogram data/neghip.nhdr --views 3 --pitch 10 --bins 16 --ray-spacing 2 --json " +
                             json_path.string() + " --csv " + csv_path.string(), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("device"), std::string::npos);
    std::ifstream in(json_path);
    const auto doc = nlohmann::json::parse(in);
    EXPECT_EQ(doc["volume"]["dims"], nlohmann::json({66, 66, 66}));
    EXPECT_EQ(doc["volume"]["type"], "uint8");
    EXPECT_EQ(doc["volume"]["range"], nlohmann::json({0.0, 255.0}));
    EXPECT_EQ(doc["settings"]["bins"], 16);
    EXPECT_EQ(doc["settings"]["interpolation"], "trilinear");
    EXPECT_EQ(doc["settings"]["image"][0], 58);  // ceil(2r/h) = ceil(sqrt(3)*66/2) = 58
    EXPECT_TRUE(doc["device"].is_string());
    ASSERT_EQ(doc["views"].size(), 3u);
    EXPECT_DOUBLE_EQ(doc["views"][1]["yaw"].get<double>(), 120.0);
    EXPECT_DOUBLE_EQ(doc["views"][1]["pitch"].get<double>(), 10.0);
    for (const auto& v : doc["views"]) {
        ASSERT_EQ(v["visibility"].size(), 16u);
        double total = 0;
        for (std::size_t b = 0; b < 16; ++b) {
            const double s = v["visibility_sum"][b], c = v["count"][b], m = v["visibility"][b];
            EXPECT_DOUBLE_EQ(m, c > 0 ? s / c : 0.0);
            total += s;
        }
        EXPECT_NEAR(total, v["ray_opacity_sum"].get<double>(), 1e-9 * total);
        EXPECT_EQ(v["ert_bound"], 0.0);
    }
    std::ifstream csv(csv_path);
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "view,yaw,pitch,bin,visibility,visibility_sum,count");
    int lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, 3 * 16);
}

void expect_clean_failure(const std::string& args, const std::string& names, const std::string& key_word) {
    const auto dir = test::temp_dir("hist-bad");
    const auto out = dir / "out.json";
    const Result r = run(args + " --json " + out.string(), dir);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_FALSE(std::filesystem::exists(out)) << "half-written output for " << args;
    EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(key_word), std::string::npos) << r.err;
    int error_lines = 0;  // the device line may come first; the error itself is one line
    std::istringstream lines(r.err);
    for (std::string line; std::getline(lines, line);) error_lines += line.find("error:") != std::string::npos;
    EXPECT_EQ(error_lines, 1) << r.err;
    EXPECT_EQ(r.err.find("terminate"), std::string::npos) << r.err;
}

TEST(HistogramCli, BadInputFailsCleanly) {
    const auto dir = test::temp_dir("hist-inputs");
    // a truncated raw file behind a valid header
    test::write_file(dir / "short.raw", std::string(1000, '\1'));
    test::write_file(dir / "short.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 16 16 16\nencoding: raw\ndata file: short.raw\n");
    expect_clean_failure("histogram " + (dir / "short.nhdr").string(), "short", "bytes");
    // a lying header: absurd sizes
    test::write_file(dir / "huge.nhdr", "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\ndata file: short.raw\n");
    expect_clean_failure("histogram " + (dir / "huge.nhdr").string(), "huge.nhdr", "");
    // NaN in float data
    std::string floats(8 * 4, '\0');
    const float nan = std::nanf("");
    std::memcpy(&floats[12], &nan, 4);
    test::write_file(dir / "nan.raw", floats);
    expect_clean_failure("histogram " + (dir / "nan.raw").string() + " --dims 2 2 2 --type float32", "nan.raw", "NaN");
    // a NaN-like TF: alpha outside [0, 1]
    test::write_file(dir / "bad.tf.json", R"({"opacity": [[0, 0], [1, 2]]})");
    expect_clean_failure("histogram data/neghip.nhdr --tf " + (dir / "bad.tf.json").string(), "bad.tf.json", "alpha");
    // unknown format, missing file, bad options
    expect_clean_failure("histogram " + (dir / "missing.nrrd").string(), "missing.nrrd", "");
    expect_clean_failure("histogram data/neghip.nhdr --bins 0", "--bins", "");
    expect_clean_failure("histogram data/neghip.nhdr --step -1", "--step", "");
    expect_clean_failure("histogram data/neghip.nhdr --ray-spacing 0.001", "ray spacing", "rays per side");
    expect_clean_failure("histogram data/neghip.nhdr --device no-such-device", "no-such-device", "");
}

// The result TF of `optimize` carries its exact table (a per-slice table for the depth heuristic): `histogram --tf`
// on it computes from that table, so it reproduces the result histogram optimize reported, to the last bit. It read
// the TF's control points before (a difference of up to 0.031 in a bin's visibility).
TEST(HistogramCli, AnOptimizedTfReproducesTheResultHistogram) {
    const auto dir = test::temp_dir("hist-optimized");
    const std::string tf = (dir / "o.json").string(), prefix = (dir / "h").string();
    const Result opt = run("optimize data/neghip.nhdr --method heuristic --interval 0.4 0.6 --scale 2 -o " + tf +
                               " --histograms " + prefix, dir);
    ASSERT_EQ(opt.status, 0) << opt.err;
    ASSERT_TRUE(nlohmann::json::parse(test::read_file(tf)).contains("table"));
    const Result hist = run("histogram data/neghip.nhdr --tf " + tf + " --json " + (dir / "again.json").string(), dir);
    ASSERT_EQ(hist.status, 0) << hist.err;
    const auto result = nlohmann::json::parse(test::read_file(prefix + ".result.json"));
    const auto again = nlohmann::json::parse(test::read_file(dir / "again.json"));
    ASSERT_EQ(result["views"].size(), 1u);
    ASSERT_EQ(again["views"].size(), 1u);
    ASSERT_EQ(result["views"][0]["visibility"].size(), 32u);  // optimize's histograms carry the means alone
    EXPECT_EQ(result["views"][0]["visibility"], again["views"][0]["visibility"]);
    // A table of other entries than --tf-entries is refused, naming the file.
    expect_clean_failure("histogram data/neghip.nhdr --tf " + tf + " --tf-entries 128", "o.json", "entries");
}

// 65536 bins need more local memory per work-group than a CPU device has (PoCL: 512 KiB): PoCL aborts the process
// inside clEnqueueNDRangeKernel, so the launch must refuse first, with one line naming the kernel and the bins.
TEST(HistogramCli, BinsBeyondTheDevicesLocalMemoryFailCleanly) {
    // PoCL's local memory is the CPU's L2 cache (512 KiB to 2 MiB here): a cap of 256 KiB makes 65536 bins too many on
    // every machine, through the same check as a device's own limit.
    ASSERT_EQ(setenv("VISHIST_DEVICE_LOCAL_MEMORY_LIMIT", "256K", 1), 0);
    const struct Unset {
        ~Unset() { unsetenv("VISHIST_DEVICE_LOCAL_MEMORY_LIMIT"); }
    } unset;
    expect_clean_failure("histogram data/neghip.nhdr --bins 65536", "local memory", "fewer bins");
    const Result r = run("histogram data/neghip.nhdr --bins 65536", test::temp_dir("hist-bins"));
    EXPECT_FALSE(WIFSIGNALED(r.status)) << r.err;  // killed by an abort before the check
    EXPECT_EQ(WEXITSTATUS(r.status), 1) << r.err;
}

}  // namespace
}  // namespace vh

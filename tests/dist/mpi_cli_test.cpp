// `mpirun --oversubscribe -np N vishist histogram | sweep | optimize` (N = 1, 2, 3) against one process: the outputs
// byte for byte (JSON compared with its timing_ms, the only run-dependent field, removed), and an error on one rank
// ending every rank with that rank's message. Built only with MPI (VISHIST_MPI), where these runs must pass.
#ifdef VISHIST_MPIEXEC
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cl/kernel_config.hpp"
#include "io/volume_reader.hpp"
#include "render/kernel_view.hpp"
#include "render/view_geometry.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {


std::string quote(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

struct Result {
    int status;
    std::string err;
};

// Runs `vishist ARGS` in the project folder, under mpirun with `ranks` processes (0: no mpirun). `launch` replaces
// the whole launcher part (for MPMD runs). Running as root needs Open MPI's two opt-in variables.
Result run(int ranks, const std::string& args, const std::filesystem::path& dir, const std::string& launch = "") {
    const std::string mpi_env =
        "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none ";
    std::string prefix;
    if (!launch.empty()) prefix = mpi_env + launch;
    else if (ranks > 0)
        prefix = mpi_env + "'" VISHIST_MPIEXEC "' --oversubscribe --bind-to none -np " + std::to_string(ranks) + " '" +
                 VISHIST_BINARY + "' ";
    else prefix = "'" VISHIST_BINARY "' ";
    const auto err_path = dir / "stderr.txt";
    const std::string command = "cd " + quote(test::project_dir()) + " && " + prefix + args + " > " +
                                quote(dir / "stdout.txt") + " 2> " + quote(err_path);
    const int status = std::system(command.c_str());
    return {status, test::read_file(err_path)};
}

// A histogram JSON without its timings (wall clock, differs between any two runs), dumped again: every number
// prints in its shortest round-trip form, so equal text means equal bits.
std::string without_timing(const std::filesystem::path& path) {
    nlohmann::json doc = nlohmann::json::parse(test::read_file(path));
    doc.erase("timing_ms");
    doc.erase("wall_seconds");
    return doc.dump(1);
}

class MpiCli : public ::testing::Test {
protected:
    std::filesystem::path dir = test::temp_dir("mpi-cli");
};

TEST_F(MpiCli, HistogramOfEveryShippedVolumeIsByteIdenticalForOneTwoAndThreeRanks) {
    for (const std::string volume : {"data/neghip.nhdr", "data/engine_crop.nhdr", "data/headsq_quarter.nhdr"}) {
        const std::string args = "histogram " + volume + " --views 5 --pitch 20 --bins 32 --step 1.5 --ray-spacing 2";
        ASSERT_EQ(run(0, args + " --json " + quote(dir / "one.json") + " --csv " + quote(dir / "one.csv"), dir).status, 0);
        const std::string json = without_timing(dir / "one.json"), csv = test::read_file(dir / "one.csv");
        ASSERT_GT(csv.size(), 100u);
        for (int n = 1; n <= 3; ++n) {
            const std::filesystem::path j = dir / ("n" + std::to_string(n) + ".json"),
                                        c = dir / ("n" + std::to_string(n) + ".csv");
            const Result r = run(n, args + " --json " + quote(j) + " --csv " + quote(c), dir);
            ASSERT_EQ(r.status, 0) << volume << " -np " << n << ": " << r.err;
            EXPECT_EQ(without_timing(j), json) << volume << " -np " << n;
            EXPECT_EQ(test::read_file(c), csv) << volume << " -np " << n;
        }
    }
}

TEST_F(MpiCli, StdoutJsonAndMoreRanksThanViewsAndFloatPrecision) {
    // JSON to stdout comes from rank 0 alone; 4 ranks for 3 views leave one rank without a view.
    const std::string args = "histogram data/neghip.nhdr --views 3 --yaw 10 --bins 16 --ray-spacing 3 --precision float";
    ASSERT_EQ(run(0, args, dir).status, 0);
    const std::string one = test::read_file(dir / "stdout.txt");
    test::write_file(dir / "one.json", one);
    const Result r = run(4, args, dir);
    ASSERT_EQ(r.status, 0) << r.err;
    test::write_file(dir / "four.json", test::read_file(dir / "stdout.txt"));
    EXPECT_EQ(without_timing(dir / "four.json"), without_timing(dir / "one.json"));
}

TEST_F(MpiCli, SweepFigureAndJsonAreByteIdentical) {
    const std::string args = "sweep data/neghip.nhdr --tf data/neghip.tf.json --views 7 --bins 16 --ray-spacing 3 "
                             "--figure-size 300";
    ASSERT_EQ(run(0, args + " -o " + quote(dir / "one.png") + " --json " + quote(dir / "one.json"), dir).status, 0);
    for (int n = 2; n <= 3; ++n) {
        const std::filesystem::path png = dir / ("n" + std::to_string(n) + ".png"),
                                    json = dir / ("n" + std::to_string(n) + ".json");
        const Result r = run(n, args + " -o " + quote(png) + " --json " + quote(json), dir);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(test::read_file(png), test::read_file(dir / "one.png")) << "-np " << n;
        EXPECT_EQ(without_timing(json), without_timing(dir / "one.json")) << "-np " << n;
    }
}

// The GA's generations split across ranks by TFs: result TF, report (less wall time) and histograms the same bytes.
TEST_F(MpiCli, OptimizeGaSingleAndMultiViewIsByteIdentical) {
    const std::string vol = "data/neghip.nhdr";
    ASSERT_EQ(run(0, "histogram " + vol + " --views 3 --pitch 15 --bins 16 --ray-spacing 3 --json " +
                         quote(dir / "h.json"), dir).status, 0);
    ASSERT_EQ(run(0, "goal " + quote(dir / "h.json") + " --interval 0.3 0.5 --scale 2 --all-views -o " +
                         quote(dir / "g.json"), dir).status, 0);
    const std::vector<std::string> searches = {
        "optimize " + vol + " --interval 0.3 0.6 --scale 2 --yaw 30 --pitch 10 --method ga --population 10 "
        "--excluded 2 --generations 3 --bins 16 --ray-spacing 3",
        "optimize " + vol + " --goal " + quote(dir / "g.json") + " --method ga --population 8 --excluded 2 "
        "--generations 3 --ray-spacing 3",
        "optimize " + vol + " --interval 0.3 0.6 --scale 2 --method heuristic --bins 16 --ray-spacing 3"};
    for (std::size_t s = 0; s < searches.size(); ++s) {
        // The same output paths in every run (the report names them), each run's files renamed after it.
        const std::string outputs = " -o " + quote(dir / "out.tf.json") + " --report " +
                                    quote(dir / "out.report.json") + " --histograms " + quote(dir / "out");
        auto keep = [&](const std::string& tag) {
            for (const char* f : {".tf.json", ".report.json", ".start.json", ".goal.json", ".result.json"})
                std::filesystem::rename(dir / ("out" + std::string(f)), dir / (tag + f));
        };
        const Result one = run(0, searches[s] + outputs, dir);
        ASSERT_EQ(one.status, 0) << one.err;
        keep("one");
        for (int n = 2; n <= 3; ++n) {
            const std::string tag = "n" + std::to_string(n);
            const Result r = run(n, searches[s] + outputs, dir);
            ASSERT_EQ(r.status, 0) << r.err;
            keep(tag);
            const std::string what = "search " + std::to_string(s) + ", -np " + std::to_string(n);
            EXPECT_EQ(test::read_file(dir / (tag + ".tf.json")), test::read_file(dir / "one.tf.json")) << what;
            EXPECT_EQ(without_timing(dir / (tag + ".report.json")), without_timing(dir / "one.report.json")) << what;
            for (const char* h : {".start.json", ".goal.json", ".result.json"})
                EXPECT_EQ(test::read_file(dir / (tag + h)), test::read_file(dir / ("one" + std::string(h)))) << what << h;
        }
    }
}


// The fixed-point unit 2^-f of a histogram run (render/kernel_view.hpp), for the two-pass bound of docs/scale-out.md.
double fixed_unit(const std::string& volume_path, const nlohmann::json& run) {
    const Volume volume = read_volume((test::project_dir() / volume_path).string());
    const View first{run["views"][0]["yaw"].get<double>(), run["views"][0]["pitch"].get<double>()};
    const ViewGeometry g = make_view_geometry(volume, first, run["settings"]["step"].get<double>(),
                                              run["settings"]["ray_spacing"].get<double>());
    return std::ldexp(1.0, -fixed_bits_for(g, KernelConfig{}.max_fixed_bits));
}

// `--split slabs` against the single volume: counts equal, sums within (K - 1) R 2^-f + 1e-12 sum S per bin and view,
// plus K 2^-21 S_b in float precision (docs/scale-out.md).
void expect_within_two_pass_bound(const std::string& volume, const nlohmann::json& slabs, const nlohmann::json& whole,
                                  int k, bool float_precision, const std::string& what) {
    const double unit = fixed_unit(volume, whole);
    const double rays = whole["settings"]["image"][0].get<double>() * whole["settings"]["image"][1].get<double>();
    ASSERT_EQ(slabs["views"].size(), whole["views"].size()) << what;
    for (std::size_t v = 0; v < whole["views"].size(); ++v) {
        const nlohmann::json &a = slabs["views"][v], &b = whole["views"][v];
        EXPECT_EQ(a["count"], b["count"]) << what << ", view " << v;
        double total = 0.0;
        for (const auto& x : b["visibility_sum"]) total += x.get<double>();
        EXPECT_GT(total, 0.0) << what;
        const double bound = (k - 1) * rays * unit + 1e-12 * total;
        for (std::size_t i = 0; i < b["visibility_sum"].size(); ++i) {
            const double s_b = b["visibility_sum"][i].get<double>();
            EXPECT_NEAR(a["visibility_sum"][i].get<double>(), s_b, bound + (float_precision ? k * 0x1p-21 * s_b : 0.0))
                << what << ", view " << v << ", bin " << i;
        }
    }
}

// One case of the slab split: a volume, K slabs, the views.
struct SlabCase {
    std::string volume;
    int slabs;
    std::string views;
};

// `histogram --split slabs --slabs K` under mpirun -np 1, 2, 3: the JSON (less timings) and CSV byte for byte those of
// one process without mpirun, whose counts equal the single-volume histogram's and sums lie within the bound.
void expect_slab_split_identical(const std::filesystem::path& dir, const std::vector<SlabCase>& cases) {
    for (const SlabCase& c : cases) {
        const std::string what = c.volume + " K = " + std::to_string(c.slabs) + c.views;
        const std::string args = "histogram " + quote(c.volume) + " --bins 32 --step 1.5 --ray-spacing 2" + c.views;
        ASSERT_EQ(run(0, args + " --json " + quote(dir / "whole.json"), dir).status, 0) << what;
        const std::string split = args + " --split slabs --slabs " + std::to_string(c.slabs);
        const Result one = run(0, split + " --json " + quote(dir / "one.json") + " --csv " + quote(dir / "one.csv"), dir);
        ASSERT_EQ(one.status, 0) << what << ": " << one.err;
        EXPECT_NE(one.err.find(std::to_string(c.slabs) + " depth slab(s) across 1 rank(s)"), std::string::npos) << one.err;
        expect_within_two_pass_bound(c.volume, nlohmann::json::parse(test::read_file(dir / "one.json")),
                                     nlohmann::json::parse(test::read_file(dir / "whole.json")), c.slabs,
                                     c.views.find("--precision float") != std::string::npos, what);
        const std::string json = without_timing(dir / "one.json"), csv = test::read_file(dir / "one.csv");
        for (int n = 1; n <= 3; ++n) {
            const std::filesystem::path j = dir / ("n" + std::to_string(n) + ".json"),
                                        cv = dir / ("n" + std::to_string(n) + ".csv");
            const Result r = run(n, split + " --json " + quote(j) + " --csv " + quote(cv), dir);
            ASSERT_EQ(r.status, 0) << what << " -np " << n << ": " << r.err;
            EXPECT_NE(r.err.find("across " + std::to_string(n) + " rank(s)"), std::string::npos) << r.err;
            EXPECT_EQ(without_timing(j), json) << what << " -np " << n;
            EXPECT_EQ(test::read_file(cv), csv) << what << " -np " << n;
        }
    }
}

// Slabs across ranks: K = 2, 3, 5 over 1, 2, 3 ranks (K not a multiple of N; K = 2 on 3 ranks leaves one without a
// slab), oblique sweeps crossing the slabs upward and downward, straight down the z axis, float precision.
TEST_F(MpiCli, SlabsAcrossRanksAreByteIdenticalToOneProcessAndMatchTheSingleVolume) {
    expect_slab_split_identical(dir, {{"data/neghip.nhdr", 5, " --views 4 --pitch 35"},
                                      {"data/engine_crop.nhdr", 3, " --views 3 --pitch -50"},
                                      {"data/headsq_quarter.nhdr", 2, " --yaw 20 --pitch -90"},
                                      {"data/neghip.nhdr", 3, " --views 2 --pitch 60 --precision float"}});
}

// A device limit below the volume's size (which the whole-volume engine refuses): `--split slabs --slabs 0` on 2 ranks
// takes the slab count from the device (at least one slab per rank) and writes the bytes of one process given that K.
TEST_F(MpiCli, SlabsAcrossRanksFromAForcedSmallDeviceLimit) {
    const std::string args = "histogram data/engine_crop.nhdr --views 3 --pitch -35 --bins 32 --ray-spacing 2 "
                             "--split slabs --csv " + quote(dir / "limited.csv");
    const std::string launch = "VISHIST_DEVICE_MEMORY_LIMIT=200K '" VISHIST_MPIEXEC "' --oversubscribe --bind-to none "
                               "-np 2 '" VISHIST_BINARY "' ";
    const Result r = run(2, args + " --slabs 0", dir, launch);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::size_t at = r.err.find(" depth slab(s) across 2 rank(s)");
    ASSERT_NE(at, std::string::npos) << r.err;
    const int k = std::stoi(r.err.substr(r.err.rfind(' ', at - 1) + 1));
    EXPECT_GE(k, 3) << r.err;  // 278 528 voxel bytes in slabs of at most half of 200 KiB: at least 3
    const Result one = run(0, "histogram data/engine_crop.nhdr --views 3 --pitch -35 --bins 32 --ray-spacing 2 "
                              "--split slabs --slabs " + std::to_string(k) + " --csv " + quote(dir / "one.csv"), dir);
    ASSERT_EQ(one.status, 0) << one.err;
    EXPECT_EQ(test::read_file(dir / "limited.csv"), test::read_file(dir / "one.csv"));
    const Result whole = run(2, "histogram data/engine_crop.nhdr --bins 32", dir, launch);
    EXPECT_NE(whole.status, 0);  // without slabs the volume does not fit
}

class DatasetsMpiCli : public MpiCli {};

TEST_F(DatasetsMpiCli, SlabsAcrossRanksAreByteIdenticalToOneProcess) {
    VISHIST_REQUIRE_DATASETS();
    expect_slab_split_identical(dir, {{test::shared_data("engine/engine.nhdr").string(), 5, " --views 3 --pitch 25"},
                                      {test::shared_data("cthead/CThead.nhdr").string(), 4, " --views 2 --pitch -40"}});
}

// An error on rank 1 only (its kernels cannot be read) ends both ranks: non-zero exit, that rank's one line, no
// output written, and no rank left waiting.
TEST_F(MpiCli, AnErrorOnOneRankEndsAllRanksWithItsMessage) {
    const std::string args = " histogram data/neghip.nhdr --views 4 --bins 16 --ray-spacing 3 --json " +
                             quote(dir / "out.json");
    const std::string launch = "timeout 120 '" VISHIST_MPIEXEC "' --oversubscribe --bind-to none -np 1 '" VISHIST_BINARY
                               "'" + args + " : -np 1 env VISHIST_KERNEL_DIR=/nonexistent-kernels '" VISHIST_BINARY "'";
    const Result r = run(2, args, dir, launch);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(WEXITSTATUS(r.status), 124) << "ranks left waiting: " << r.err;
    EXPECT_NE(r.err.find("vishist: error: rank 1: /nonexistent-kernels"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));
    // A bad option fails on every rank: one line, from rank 0.
    const Result bad = run(2, "histogram data/neghip.nhdr --bins 0", dir);
    EXPECT_NE(bad.status, 0);
    EXPECT_NE(bad.err.find("vishist: error: rank 0: --bins"), std::string::npos) << bad.err;
    EXPECT_EQ(bad.err.find("rank 1:"), std::string::npos) << bad.err;
    // An error on rank 0 after the gather (its output folder is missing) ends rank 1 at its last agreement.
    const Result late = run(3, "histogram data/neghip.nhdr --views 4 --bins 16 --ray-spacing 3 --json " +
                                   quote(dir / "missing" / "out.json"), dir);
    EXPECT_NE(late.status, 0);
    EXPECT_NE(late.err.find("vishist: error: rank 0: "), std::string::npos) << late.err;
}

}  // namespace
}  // namespace vh
#endif

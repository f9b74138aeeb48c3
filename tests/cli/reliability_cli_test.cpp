// The CLI's promises under faults (docs/reliability.md): outputs through symlinks, FIFOs and "-" go where the user
// points; a full file system (RLIMIT_FSIZE), an unwritable folder, Ctrl-C during a sweep and a device too small for
// the volume each end with one clear line, a non-zero exit and no partial output; the reproducers of issue 12 fail.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace vh {
namespace {

namespace fs = std::filesystem;

using Result = test::CliRun;
Result run(const std::string& args, const fs::path& dir, const std::string& prefix = "") {
    return test::run_vishist(args, dir, prefix);
}

int error_lines(const std::string& err) {
    int n = 0;
    std::istringstream lines(err);
    for (std::string line; std::getline(lines, line);) n += line.find("error:") != std::string::npos;
    return n;
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

const std::string kSmall = "histogram data/neghip.nhdr --views 2 --bins 8 --ray-spacing 3";

TEST(ReliabilityCli, JsonThroughASymlinkUpdatesTheTargetAndKeepsTheLink) {
    const auto dir = test::temp_dir("rel-link");
    fs::create_directories(dir / "store");
    test::write_file(dir / "store/h.json", "old");
    fs::create_symlink(dir / "store/h.json", dir / "h.json");
    const Result r = run(kSmall + " --json " + (dir / "h.json").string(), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(dir / "h.json"));
    EXPECT_EQ(nlohmann::json::parse(test::read_file(dir / "store/h.json"))["settings"]["bins"], 8);
    EXPECT_EQ(names_in(dir / "store"), std::vector<std::string>{"h.json"});
}

TEST(ReliabilityCli, JsonIntoAFifoAndToStandardOutput) {
    const auto dir = test::temp_dir("rel-fifo");
    const auto fifo = dir / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] { received = test::read_file(fifo); });
    const Result r = run(kSmall + " --json " + fifo.string(), dir);
    reader.join();
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(received)["views"].size(), 2u);
    struct stat st {};
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    const Result dash = run(kSmall + " --json - --csv " + (dir / "h.csv").string(), dir);
    ASSERT_EQ(dash.status, 0) << dash.err;
    EXPECT_EQ(nlohmann::json::parse(dash.out)["settings"]["bins"], 8);
    EXPECT_FALSE(fs::exists(test::project_dir() / "-"));
}

TEST(ReliabilityCli, FullFileSystemFailsCleanlyAndKeepsTheOldFile) {
    const auto dir = test::temp_dir("rel-full");
    // A 4096-bin histogram gives a goal file of about 200 KB. `goal` needs no OpenCL device, whose compiler would
    // itself trip over the limit (PoCL writes its kernel cache on every run).
    const Result h = run("histogram data/neghip.nhdr --views 1 --bins 4096 --ray-spacing 3 --json " +
                             (dir / "h.json").string(), dir);
    ASSERT_EQ(h.status, 0) << h.err;
    test::write_file(dir / "goal.json", "old contents");
    // ulimit -f counts 1024-byte blocks: 16 KiB is far below the goal file.
    const Result r = run("goal " + (dir / "h.json").string() + " --interval 0.2 0.4 --scale 2 -o " +
                             (dir / "goal.json").string(), dir, "ulimit -f 16 &&");
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(error_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("goal.json: write failed: File too large (the output was not changed)"), std::string::npos)
        << r.err;
    EXPECT_EQ(test::read_file(dir / "goal.json"), "old contents");
    EXPECT_EQ(names_in(dir), (std::vector<std::string>{"goal.json", "h.json", "stderr.txt", "stdout.txt"}));
}

TEST(ReliabilityCli, ADeviceCommandUnderAFileSizeLimitSaysTheLimitInOneLine) {
    const auto dir = test::temp_dir("rel-fsize-build");
    // A fresh PoCL cache and no program cache, so the kernels must be compiled, and PoCL cannot write what it compiles
    // under 16 KiB: the build fails, and the user must learn why in one line.
    const std::string env = "POCL_CACHE_DIR='" + (dir / "pocl").string() + "' VISHIST_PROGRAM_CACHE=off";
    const Result r = run(kSmall + " --json " + (dir / "h.json").string(), dir, "ulimit -f 16 && " + env);
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(error_lines(r.err), 1) << r.err;
    const std::string error = r.err.substr(std::min(r.err.find("vishist: error:"), r.err.size()));
    EXPECT_EQ(std::count(error.begin(), error.end(), '\n'), 1) << r.err;  // the build log too is on that line
    EXPECT_NE(r.err.find("under a file-size limit of 16 KiB (ulimit -f"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "h.json"));
}

TEST(ReliabilityCli, UnwritableFolderFailsCleanly) {
    const auto dir = test::temp_dir("rel-ro");
    fs::create_directories(dir / "ro");
    ::chmod((dir / "ro").c_str(), 0555);
    // Root ignores permission bits, so the command runs as nobody (setpriv) when the test runs as root.
    // PoCL then needs a kernel cache folder it may write.
    fs::create_directories(dir / "pocl-cache");
    ::chmod((dir / "pocl-cache").c_str(), 0777);
    const std::string prefix = ::geteuid() == 0 ? "POCL_CACHE_DIR=" + (dir / "pocl-cache").string() +
                                                      " setpriv --reuid=65534 --regid=65534 --clear-groups"
                                                : "";
    const Result r = run(kSmall + " --json " + (dir / "ro/h.json").string(), dir, prefix);
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(error_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("cannot create a file in " + (dir / "ro").string()), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir / "ro"));
}

TEST(ReliabilityCli, CtrlCDuringASweepLeavesNoOutput) {
    const auto dir = test::temp_dir("rel-sigint");
    const auto png = dir / "sweep.png", json = dir / "sweep.json", err = dir / "stderr.txt";
    const std::string vol = (test::project_dir() / "data/headsq_quarter.nhdr").string();
    const pid_t pid = test::spawn_vishist(
        {"sweep", vol, "--views", "100000", "--ray-spacing", "0.5", "-o", png.string(), "--json", json.string()}, err);
    ASSERT_GT(pid, 0);
    // Wait until it has opened the device (its first line), so the signal lands in the sweep, not in start-up.
    for (int i = 0; i < 600 && test::read_file(err).find("device") == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::this_thread::sleep_for(std::chrono::seconds(1));
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const std::string message = test::read_file(err);
    EXPECT_NE(message.find("interrupted (SIGINT)"), std::string::npos) << message;
    EXPECT_EQ(error_lines(message), 1) << message;
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"stderr.txt"});  // no PNG, no JSON, no temporary file
}

// An output into a folder that does not exist, or onto a folder, fails before the volume is read and the device
// opened (no "vishist: device" line), not after minutes of work; one line naming the path, exit 1, nothing written.
TEST(ReliabilityCli, AWrongOutputPathFailsBeforeTheWork) {
    const auto dir = test::temp_dir("rel-early");
    const std::string missing = (dir / "no/such/folder/out").string(), folder = dir.string();
    const std::string vol = "data/neghip.nhdr --ray-spacing 3";
    const std::string commands[] = {
        "histogram " + vol + " --json " + missing + ".json",
        "histogram " + vol + " --json " + (dir / "ok.json").string() + " --csv " + folder,
        "sweep " + vol + " --views 2 -o " + missing + ".png",
        "sweep " + vol + " --views 2 -o " + (dir / "ok.png").string() + " --json " + missing + ".json",
        "render " + vol + " -o " + folder,
        "optimize " + vol + " --method heuristic --interval 0.4 0.6 --scale 2 -o " + missing + ".json",
        "optimize " + vol + " --method heuristic --interval 0.4 0.6 --scale 2 -o " + (dir / "ok.json").string() +
            " --histograms " + missing,
    };
    for (const std::string& args : commands) {
        const Result r = run(args, dir);
        EXPECT_EQ(r.status, 1) << args << "\n" << r.err;
        EXPECT_EQ(r.err.find("vishist: device"), std::string::npos) << args << ": failed after opening the device\n" << r.err;
        EXPECT_EQ(error_lines(r.err), 1) << args << "\n" << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": one line\n" << r.err;
        EXPECT_EQ(names_in(dir), (std::vector<std::string>{"stderr.txt", "stdout.txt"})) << args;
    }
}

TEST(ReliabilityCli, VolumeLargerThanTheDeviceAllocationIsRefusedBeforeUpload) {
    const auto dir = test::temp_dir("rel-devmem");
    // neghip is 287496 bytes; a 256 KiB cap (docs/reliability.md) stands in for a small device.
    const Result r = run(kSmall + " --json " + (dir / "h.json").string(), dir, "VISHIST_DEVICE_MEMORY_LIMIT=256K");
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(error_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("the volume data/neghip.nhdr needs one device buffer of 287496 bytes"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("largest allocation"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("262144 bytes"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--device"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "h.json"));
    const Result bad = run(kSmall, dir, "VISHIST_DEVICE_MEMORY_LIMIT=lots");
    EXPECT_NE(bad.status, 0);
    EXPECT_NE(bad.err.find("VISHIST_DEVICE_MEMORY_LIMIT is 'lots'"), std::string::npos) << bad.err;
}

// Issue 12's reproducers: `goal` must not write a goal file from "bins": 1e10, and `distance` must not print 0 for
// counts of 1e300.
TEST(ReliabilityCli, HistogramFilesWithOutOfRangeNumbersAreRejected) {
    const auto dir = test::temp_dir("rel-numbers");
    const Result good = run(kSmall + " --json " + (dir / "h.json").string(), dir);
    ASSERT_EQ(good.status, 0) << good.err;
    auto doc = nlohmann::json::parse(test::read_file(dir / "h.json"));
    auto bins = doc;
    bins["settings"]["bins"] = 1e10;
    std::ofstream(dir / "bins.json") << bins.dump();
    const Result g = run("goal " + (dir / "bins.json").string() + " --interval 0.2 0.4 --scale 2 -o " +
                             (dir / "goal.json").string(), dir);
    EXPECT_NE(g.status, 0);
    EXPECT_NE(g.err.find("\"settings.bins\" is 10000000000, must be a whole number in [1, 65536]"), std::string::npos) << g.err;
    EXPECT_FALSE(fs::exists(dir / "goal.json"));
    auto counts = doc;
    counts["views"][0]["count"][0] = 1e300;
    std::ofstream(dir / "counts.json") << counts.dump();
    const Result d = run("distance " + (dir / "counts.json").string() + " " + (dir / "h.json").string() + " --metric l1",
                         dir);
    EXPECT_NE(d.status, 0);
    EXPECT_NE(d.err.find("\"views[0].count[0]\" is 1.0000000000000001e+300"), std::string::npos) << d.err;
    EXPECT_EQ(error_lines(d.err), 1) << d.err;
}

}  // namespace
}  // namespace vh

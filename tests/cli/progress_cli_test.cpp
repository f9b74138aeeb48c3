// Progress and interruption of the long commands (docs/reliability.md, "Progress and Ctrl-C"): the --progress line's format, nothing
// without it off a terminal (the outputs unchanged), Ctrl-C in the middle of histogram --views, render and optimize
// (exit 130, one line, no output file); and VISHIST_KERNEL_CONFIG=gpu, which runs the GPU configuration on PoCL with
// the CPU configuration's results.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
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

std::vector<std::string> lines_starting(const std::string& text, const std::string& start) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (line.rfind(start, 0) == 0) out.push_back(line);
    return out;
}

// Every progress line of WHAT counting ITEMS has the documented form; the last one is the finished line.
void expect_progress_lines(const std::string& err, const std::string& what, const std::string& items, int total) {
    const auto lines = lines_starting(err, "vishist: " + what + ": ");
    ASSERT_FALSE(lines.empty()) << err;
    const std::regex running("vishist: " + what + ": [0-9]{1,2}% \\([0-9]+/" + std::to_string(total) + " " + items +
                             "\\)(, [0-9]+ (s|min [0-9]{2} s|h [0-9]{2} min) left)?");
    const std::regex finished("vishist: " + what + ": 100% \\(" + std::to_string(total) + "/" +
                              std::to_string(total) + " " + items + "\\) in [0-9]+ (s|min [0-9]{2} s|h [0-9]{2} min)");
    for (std::size_t i = 0; i + 1 < lines.size(); ++i) EXPECT_TRUE(std::regex_match(lines[i], running)) << lines[i];
    EXPECT_TRUE(std::regex_match(lines.back(), finished)) << lines.back();
    EXPECT_EQ(err.find('\r'), std::string::npos);  // not a terminal: plain lines
}

const std::string kHistogram = "histogram data/neghip.nhdr --views 4 --bins 8 --ray-spacing 2";

TEST(ProgressCli, HistogramViewsReportDoneTotalAndTimeLeft) {
    const auto dir = test::temp_dir("progress-hist");
    const Result quiet = run(kHistogram + " --json " + (dir / "a.json").string(), dir);
    ASSERT_EQ(quiet.status, 0) << quiet.err;
    EXPECT_TRUE(lines_starting(quiet.err, "vishist: histogram:").empty()) << quiet.err;  // off a terminal: nothing
    EXPECT_EQ(quiet.err.find('%'), std::string::npos) << quiet.err;
    const Result shown = run(kHistogram + " --progress --json " + (dir / "b.json").string(), dir);
    ASSERT_EQ(shown.status, 0) << shown.err;
    expect_progress_lines(shown.err, "histogram", "views", 4);
    // The progress changes nothing else: the same histograms, and the same stderr once its lines are left out.
    auto a = nlohmann::json::parse(test::read_file(dir / "a.json")), b = nlohmann::json::parse(test::read_file(dir / "b.json"));
    EXPECT_EQ(a["views"], b["views"]);
    const Result off = run(kHistogram + " --no-progress --json " + (dir / "c.json").string(), dir);
    ASSERT_EQ(off.status, 0) << off.err;
    EXPECT_TRUE(lines_starting(off.err, "vishist: histogram:").empty()) << off.err;
    const Result both = run(kHistogram + " --progress --no-progress", dir);
    EXPECT_NE(both.status, 0);
    EXPECT_NE(both.err.find("--progress excludes --no-progress"), std::string::npos) << both.err;
}

TEST(ProgressCli, OneViewReportsItsRowChunks) {
    const auto dir = test::temp_dir("progress-one");
    // headsq at ray spacing 0.5 is a few times the chunk target: several lines within the one view.
    const Result r = run("histogram data/headsq_quarter.nhdr --bins 8 --ray-spacing 0.5 --progress --json " +
                             (dir / "h.json").string(), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    expect_progress_lines(r.err, "histogram", "views", 1);
}

// Out of core (a device limit below the volume): progress counts the slab launches, 3 slabs for each of the two
// groups of views (crossing the slabs up and down), and the command says what it wrote.
TEST(ProgressCli, OutOfCoreHistogramReportsItsSlabLaunches) {
    const auto dir = test::temp_dir("progress-slabs");
    const Result r = run("histogram data/neghip.nhdr --views 3 --bins 8 --slabs 0 --progress --json " +
                             (dir / "h.json").string(), dir, "VISHIST_DEVICE_MEMORY_LIMIT=300000");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("in 3 depth slabs"), std::string::npos) << r.err;
    expect_progress_lines(r.err, "histogram", "slab launches", 6);
    EXPECT_NE(r.err.find("vishist: wrote " + (dir / "h.json").string()), std::string::npos) << r.err;
}

TEST(ProgressCli, SweepRenderAndOptimizeReportProgress) {
    const auto dir = test::temp_dir("progress-cmds");
    const Result sweep = run("sweep data/neghip.nhdr --views 6 --ray-spacing 2 --figure-size 300 --progress -o " +
                                 (dir / "s.png").string(), dir);
    ASSERT_EQ(sweep.status, 0) << sweep.err;
    expect_progress_lines(sweep.err, "sweep", "views", 6);
    EXPECT_FALSE(lines_starting(sweep.err, "vishist: centre image: 100% (").empty()) << sweep.err;
    EXPECT_NE(sweep.err.find(" in 1 launch = "), std::string::npos) << sweep.err;
    const Result render = run("render data/neghip.nhdr --size 64 40 --progress -o " + (dir / "r.png").string(), dir);
    ASSERT_EQ(render.status, 0) << render.err;
    expect_progress_lines(render.err, "render", "rows", 40);
    const Result quiet = run("render data/neghip.nhdr --size 64 40 -o " + (dir / "q.png").string(), dir);
    ASSERT_EQ(quiet.status, 0) << quiet.err;
    EXPECT_TRUE(lines_starting(quiet.err, "vishist: render:").empty()) << quiet.err;
    EXPECT_EQ(test::read_file(dir / "r.png"), test::read_file(dir / "q.png"));
    const Result optimize = run("optimize data/neghip.nhdr --method ga --interval 0.2 0.4 --scale 2 --population 8 --excluded 2 "
                                "--generations 3 --ray-spacing 3 --progress -o " + (dir / "t.json").string(), dir);
    ASSERT_EQ(optimize.status, 0) << optimize.err;
    const auto lines = lines_starting(optimize.err, "vishist: optimize: ");
    ASSERT_FALSE(lines.empty()) << optimize.err;
    const std::regex form("vishist: optimize: [0-9]{1,3}% \\([0-9]+/[0-9]+ histograms\\)(, [0-9]+ s left| in [0-9]+ s)?");
    for (const auto& line : lines) EXPECT_TRUE(std::regex_match(line, form)) << line;
}

// Starts `args` with stderr into `err`, waits for a line starting with `wait_for` (the work under way), sends SIGINT.
int interrupt_when(const std::vector<std::string>& args, const fs::path& err, const std::string& wait_for) {
    const pid_t pid = test::spawn_vishist(args, err);
    EXPECT_GT(pid, 0);
    bool seen = false;
    for (int i = 0; i < 1200 && !(seen = test::read_file(err).find(wait_for) != std::string::npos); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_TRUE(seen) << "no '" << wait_for << "' in: " << test::read_file(err);
    EXPECT_EQ(::kill(pid, SIGINT), 0);
    int status = 0;
    EXPECT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    return WEXITSTATUS(status);
}

void expect_interrupted(const fs::path& dir, int status, const std::string& what) {
    EXPECT_EQ(status, 130);
    const std::string message = test::read_file(dir / "stderr.txt");
    EXPECT_NE(message.find("vishist: error: interrupted (SIGINT)"), std::string::npos) << message;
    int errors = 0;
    std::istringstream lines(message);
    for (std::string line; std::getline(lines, line);) errors += line.find("error:") != std::string::npos;
    EXPECT_EQ(errors, 1) << message;
    // It stopped part-way: the progress never reached 100%.
    EXPECT_TRUE(lines_starting(message, "vishist: " + what + ": 100%").empty()) << message;
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"stderr.txt"});  // no output, no temporary file
}

const std::string kHead = (test::project_dir() / "data/headsq_quarter.nhdr").string();

TEST(InterruptCli, CtrlCDuringHistogramViewsLeavesNoOutput) {
    const auto dir = test::temp_dir("int-hist");
    const int status = interrupt_when({"histogram", kHead, "--views", "1000", "--bins", "16", "--ray-spacing", "0.5",
                                       "--progress", "--json", (dir / "h.json").string(), "--csv",
                                       (dir / "h.csv").string()},
                                      dir / "stderr.txt", "vishist: histogram: ");
    expect_interrupted(dir, status, "histogram");
}

TEST(InterruptCli, CtrlCDuringRenderLeavesNoOutput) {
    const auto dir = test::temp_dir("int-render");
    const int status = interrupt_when({"render", kHead, "--size", "2000", "2000", "--step", "0.05", "--progress", "-o",
                                       (dir / "r.png").string()},
                                      dir / "stderr.txt", "vishist: render: ");
    expect_interrupted(dir, status, "render");
}

TEST(InterruptCli, CtrlCDuringOptimizeLeavesNoOutput) {
    const auto dir = test::temp_dir("int-opt");
    const int status = interrupt_when({"optimize", kHead, "--method", "ga", "--interval", "0.2", "0.4", "--scale", "2",
                                       "--population", "64", "--generations", "100000", "--ray-spacing", "0.5",
                                       "--progress", "-o", (dir / "t.json").string(), "--report",
                                       (dir / "r.json").string(), "--histograms", (dir / "h").string()},
                                      dir / "stderr.txt", "vishist: optimize: ");
    expect_interrupted(dir, status, "optimize");
}

TEST(KernelConfigCli, TheGpuConfigurationGivesTheSameHistograms) {
    const auto dir = test::temp_dir("kcfg-cli");
    for (const std::string interpolation : {"trilinear", "nearest"}) {
        const std::string args = "histogram data/headsq_quarter.nhdr --views 3 --pitch 20 --bins 64 --ray-spacing 1.5 "
                                 "--ert 0.01 --interpolation " + interpolation + " --json ";
        const Result cpu = run(args + (dir / "cpu.json").string(), dir);
        ASSERT_EQ(cpu.status, 0) << cpu.err;
        const Result gpu = run(args + (dir / "gpu.json").string(), dir, "VISHIST_KERNEL_CONFIG=gpu");
        ASSERT_EQ(gpu.status, 0) << gpu.err;
        const auto a = nlohmann::json::parse(test::read_file(dir / "cpu.json")), b = nlohmann::json::parse(test::read_file(dir / "gpu.json"));
        ASSERT_EQ(a["views"].size(), 3u);
        EXPECT_EQ(a["views"], b["views"]) << interpolation;  // JSON numbers round-trip doubles exactly
    }
    const Result bad = run(kHistogram, dir, "VISHIST_KERNEL_CONFIG=fast");
    EXPECT_NE(bad.status, 0);
    EXPECT_NE(bad.err.find("vishist: error: VISHIST_KERNEL_CONFIG is 'fast': expected cpu or gpu (or unset)"),
              std::string::npos) << bad.err;
}

}  // namespace
}  // namespace vh

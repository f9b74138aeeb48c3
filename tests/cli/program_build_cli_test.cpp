// The command line's program builds (docs/cli.md, "Environment"): a child's build and the program binary cache give
// the JSON of a build in the process; the cache lands in $XDG_CACHE_HOME/vishist; small volumes build in the
// process; Ctrl-C while the child builds stops the command with no output and takes the child with it.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <thread>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace vh {
namespace {

namespace fs = std::filesystem;

// The histograms of a JSON output, without the timings.
nlohmann::json results(const fs::path& json) {
    nlohmann::json j = nlohmann::json::parse(test::read_file(json));
    j.erase("timing_ms");
    return j;
}

std::size_t entries(const fs::path& dir) {
    std::size_t n = 0;
    if (fs::exists(dir))
        for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".bin";
    return n;
}

const std::string kArgs = "histogram data/neghip.nhdr --bins 16 --ray-spacing 2 --views 2 --json ";

TEST(ProgramBuildCli, AChildsBuildAndTheCacheWriteTheSameHistograms) {
    const auto dir = test::temp_dir("pbcli-same");
    const std::string pocl = "POCL_CACHE_DIR=" + (dir / "pocl").string() + " ";
    fs::create_directories(dir / "pocl");
    const auto here = test::run_vishist(kArgs + (dir / "here.json").string(), dir,
                                        pocl + "VISHIST_BUILD_CHILD=0 VISHIST_PROGRAM_CACHE=0");
    ASSERT_EQ(here.status, 0) << here.err;
    const std::string env = pocl + "XDG_CACHE_HOME=" + (dir / "xdg").string() + " VISHIST_BUILD_CHILD=1";
    const auto cold = test::run_vishist(kArgs + (dir / "cold.json").string(), dir, env);
    ASSERT_EQ(cold.status, 0) << cold.err;
    EXPECT_GE(entries(dir / "xdg" / "vishist"), 1u) << "the default cache folder is $XDG_CACHE_HOME/vishist";
    const auto warm = test::run_vishist(kArgs + (dir / "warm.json").string(), dir, env);
    ASSERT_EQ(warm.status, 0) << warm.err;
    EXPECT_EQ(results(dir / "cold.json"), results(dir / "here.json"));
    EXPECT_EQ(results(dir / "warm.json"), results(dir / "here.json"));
    EXPECT_NE(results(dir / "here.json").dump().find("visibility"), std::string::npos);
}

TEST(ProgramBuildCli, ASmallVolumeOrACacheTurnedOffWritesNoCache) {
    const auto dir = test::temp_dir("pbcli-small");
    // neghip (281 KiB) is below the child's threshold: built in the process, which stores nothing.
    const auto small = test::run_vishist(kArgs + (dir / "a.json").string(), dir,
                                         "XDG_CACHE_HOME=" + (dir / "xdg").string() + " VISHIST_BUILD_CHILD=");
    ASSERT_EQ(small.status, 0) << small.err;
    EXPECT_EQ(entries(dir / "xdg" / "vishist"), 0u);
    const auto off = test::run_vishist(kArgs + (dir / "b.json").string(), dir,
                                       "XDG_CACHE_HOME=" + (dir / "xdg").string() +
                                           " VISHIST_BUILD_CHILD=1 VISHIST_PROGRAM_CACHE=off");
    ASSERT_EQ(off.status, 0) << off.err;
    EXPECT_FALSE(fs::exists(dir / "xdg" / "vishist"));  // (PoCL keeps its own cache in $XDG_CACHE_HOME/pocl)
    EXPECT_EQ(results(dir / "a.json"), results(dir / "b.json"));
    // VISHIST_PROGRAM_CACHE names the folder.
    const auto named = test::run_vishist(kArgs + (dir / "c.json").string(), dir,
                                         "VISHIST_BUILD_CHILD=1 VISHIST_PROGRAM_CACHE=" + (dir / "mine").string());
    ASSERT_EQ(named.status, 0) << named.err;
    EXPECT_GE(entries(dir / "mine"), 1u);
}

// The pid of a child of `parent` running the program-building child, or -1.
pid_t build_child_of(pid_t parent) {
    for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream stat(e.path() / "stat");
        std::string line;
        std::getline(stat, line);
        const auto close = line.rfind(')');
        if (close == std::string::npos) continue;
        std::istringstream rest(line.substr(close + 2));
        char state = 0;
        pid_t ppid = 0;
        rest >> state >> ppid;
        if (ppid == parent && test::read_file(e.path() / "cmdline").find("--build-program-child") != std::string::npos)
            return static_cast<pid_t>(std::stoi(name));
    }
    return -1;
}

bool running(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const auto close = line.rfind(')');
    return close != std::string::npos && line.size() > close + 2 && line[close + 2] != 'Z';
}

// Sets environment variables for the spawned command and restores them after.
class ScopedEnv {
public:
    ScopedEnv(std::vector<std::pair<std::string, std::string>> vars) {
        for (auto& [name, value] : vars) {
            const char* old = std::getenv(name.c_str());
            saved_.emplace_back(name, old ? std::optional<std::string>(old) : std::nullopt);
            ::setenv(name.c_str(), value.c_str(), 1);
        }
    }
    ~ScopedEnv() {
        for (const auto& [name, old] : saved_) old ? ::setenv(name.c_str(), old->c_str(), 1) : ::unsetenv(name.c_str());
    }

private:
    std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

TEST(ProgramBuildCli, CtrlCWhileTheChildBuildsStopsTheCommandAndTheChild) {
    const auto dir = test::temp_dir("pbcli-int");
    fs::create_directories(dir / "pocl");  // an empty PoCL cache: the child compiles for seconds
    const ScopedEnv env({{"POCL_CACHE_DIR", (dir / "pocl").string()},
                         {"VISHIST_PROGRAM_CACHE", (dir / "cache").string()},
                         {"VISHIST_BUILD_CHILD", "1"}});
    const auto err = dir / "stderr.txt";
    const pid_t pid = test::spawn_vishist({"histogram", (test::project_dir() / "data/neghip.nhdr").string(), "--json",
                                           (dir / "h.json").string()},
                                          err);
    ASSERT_GT(pid, 0);
    pid_t child = -1;
    for (int i = 0; i < 600 && (child = build_child_of(pid)) < 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_GT(child, 0) << "no build child seen: " << test::read_file(err);
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_NE(test::read_file(err).find("interrupted (SIGINT)"), std::string::npos) << test::read_file(err);
    EXPECT_FALSE(fs::exists(dir / "h.json"));
    bool gone = false;
    for (int i = 0; i < 50 && !(gone = !running(child)); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_TRUE(gone) << "the build child " << child << " outlived the command";
    EXPECT_EQ(entries(dir / "cache"), 0u);
}

}  // namespace
}  // namespace vh

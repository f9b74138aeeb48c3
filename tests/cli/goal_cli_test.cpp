// Tests of `vishist goal --all-views / --curve` and `vishist optimize` with a multi-view goal, run as processes:
// closed forms, the files written, and bad input (non-zero exit, one line naming the file or option).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace vh {
namespace {

namespace fs = std::filesystem;
using Hist = std::vector<double>;


std::string quote(const std::string& s) { return "'" + s + "'"; }

struct Result {
    int code = -1;
    std::string out, err;
};

class GoalCli : public ::testing::Test {
protected:
    void SetUp() override { dir_ = test::temp_dir("goal-cli"); }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    std::string write(const std::string& name, const std::string& text) {
        test::write_file(dir_ / name, text);
        return path(name);
    }
    Result run(const std::string& args) {
        const std::string cmd = quote(VISHIST_BINARY) + " " + args + " >" + quote(path("stdout")) + " 2>" +
                                quote(path("stderr"));
        const int status = std::system(cmd.c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, test::read_file(path("stdout")), test::read_file(path("stderr"))};
    }
    void expect_error(const std::string& args, const std::vector<std::string>& needles) {
        const Result r = run(args);
        EXPECT_NE(r.code, 0) << args;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
        for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << n << " not in " << r.err;
    }
    // Three views of 4 bins.
    std::string histogram_file() {
        nlohmann::json doc;
        doc["views"] = nlohmann::json::array();
        for (int v = 0; v < 3; ++v)
            doc["views"].push_back({{"yaw", 120.0 * v}, {"pitch", 5.0}, {"visibility", Hist{1.0 + v, 2, 3, 4}},
                                    {"visibility_sum", Hist{1, 2, 3, 4}}, {"count", std::vector<int>{1, 1, 1, 1}}});
        return write("h.json", doc.dump());
    }
    fs::path dir_;
};

TEST_F(GoalCli, AllViewsMakesAMultiViewGoal) {
    const std::string h = histogram_file(), g = path("g.json");
    const Result r = run("goal " + quote(h) + " --interval 0 0.2 --scale 3 --all-views -o " + quote(g));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json doc = nlohmann::json::parse(test::read_file(g));
    ASSERT_EQ(doc.at("views").size(), 3u);
    for (int v = 0; v < 3; ++v) {
        EXPECT_EQ(doc["views"][v].at("yaw"), 120.0 * v);
        EXPECT_EQ(doc["views"][v].at("visibility").get<Hist>(), (Hist{3.0 * (1 + v), 2, 3, 4}));  // bin 0 only
        EXPECT_EQ(doc["views"][v].at("current").get<Hist>(), (Hist{1.0 + v, 2, 3, 4}));
    }
    EXPECT_EQ(doc.at("goal").get<Hist>(), doc["views"][0].at("visibility").get<Hist>());
    expect_error("goal " + quote(h) + " --interval 0 0.2 --scale 3 --all-views --view 1", {"--all-views"});
}

TEST_F(GoalCli, CurveGoalByClosedForm) {
    const std::string h = histogram_file(), g = path("g.json");
    // Factor 1 at x <= 0.25, 3 at x = 0.5, 1 again from 0.75: bin centres 0.125 0.375 0.625 0.875 -> 1, 2, 2, 1.
    const std::string c = write("c.csv", "x,factor\n0.25,1\n0.5,3\n0.75,1\n");
    const Result r = run("goal " + quote(h) + " --curve " + quote(c) + " --view 2 -o " + quote(g));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json doc = nlohmann::json::parse(test::read_file(g));
    EXPECT_EQ(doc.at("goal").get<Hist>(), (Hist{3, 4, 6, 4}));
    EXPECT_EQ(doc.at("view").at("yaw"), 240.0);
    EXPECT_EQ(doc.at("interval").get<Hist>(), (Hist{0.375, 0.625}));  // the bins the curve changes: 1 and 2
    EXPECT_EQ(doc.at("curve").size(), 3u);
    const std::string bad = write("bad.csv", "0,1\n0.5,x\n");
    expect_error("goal " + quote(h) + " --curve " + quote(bad), {"bad.csv", "line 2"});
    expect_error("goal " + quote(h) + " --curve " + quote(path("none.csv")), {"none.csv"});
    expect_error("goal " + quote(h) + " --curve " + quote(c) + " --scale 2", {"--scale"});
    expect_error("goal " + quote(h) + " --scale 2", {"--interval"});
}

TEST_F(GoalCli, OptimizeSearchesEveryViewOfAMultiViewGoal) {
    const std::string vol = (test::project_dir() / "data/neghip.nhdr").string();
    const std::string h = path("h.json"), g = path("g.json"), out = path("r.json"), rep = path("rep.json");
    ASSERT_EQ(run("histogram " + quote(vol) + " --views 2 --bins 16 --ray-spacing 3 --json " + quote(h)).code, 0);
    ASSERT_EQ(run("goal " + quote(h) + " --interval 0.3 0.5 --scale 2 --all-views -o " + quote(g)).code, 0);
    const Result r = run("optimize " + quote(vol) + " --goal " + quote(g) +
                         " --method ga --generations 3 --population 8 --excluded 2 --ray-spacing 3 --aggregate max"
                         " -o " + quote(out) + " --report " + quote(rep));
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json report = nlohmann::json::parse(test::read_file(rep));
    EXPECT_EQ(report.at("metric"), "emd-hat");  // the default metric of optimize
    EXPECT_EQ(report.at("aggregate"), "max");
    ASSERT_EQ(report.at("views").size(), 2u);
    EXPECT_EQ(report.at("views")[1].at("yaw"), 180.0);
    EXPECT_EQ(report.at("evaluations"), 2 * (1 + 8 * 3));
    expect_error("optimize " + quote(vol) + " --goal " + quote(g) + " --method ga --yaw 10 -o " + quote(out),
                 {"--yaw"});
    expect_error("optimize " + quote(vol) + " --goal " + quote(g) + " --method ga --aggregate median -o " + quote(out),
                 {"--aggregate"});
}

}  // namespace
}  // namespace vh

// Tests of `vishist distance` run as a process: printed values against closed forms, --json fields, --view,
// --field, --metric, and the error cases (non-zero exit, one line naming the file).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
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

struct ProcessResult {
    int code = -1;
    std::string out, err;
};


std::string quote(const std::string& s) { return "'" + s + "'"; }

class DistanceCli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = test::temp_dir("distance-cli");
        ASSERT_TRUE(fs::exists(VISHIST_BINARY)) << VISHIST_BINARY;
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    // Writes {"views":[{"visibility":..,"visibility_sum":..,"count":..}, ...]}; visibility_sum defaults to 2x.
    std::string write_hist(const std::string& name, const std::vector<Hist>& views, const std::vector<Hist>& sums = {}) {
        nlohmann::json doc;
        doc["views"] = nlohmann::json::array();
        for (std::size_t v = 0; v < views.size(); ++v) {
            Hist sum = v < sums.size() ? sums[v] : views[v];
            if (v >= sums.size())
                for (double& x : sum) x *= 2;
            std::vector<int> count(views[v].size(), 1);
            doc["views"].push_back({{"visibility", views[v]}, {"visibility_sum", sum}, {"count", count}});
        }
        return write_raw(name, doc.dump());
    }
    std::string write_raw(const std::string& name, const std::string& text) {
        const fs::path p = dir_ / name;
        test::write_file(p, text);
        return p.string();
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    ProcessResult run(const std::string& args) {
        const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
        const std::string cmd = quote(VISHIST_BINARY) + " distance " + args + " >" + quote(out.string()) + " 2>" +
                                quote(err.string());
        const int status = std::system(cmd.c_str());
        ProcessResult r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = test::read_file(out);
        r.err = test::read_file(err);
        return r;
    }

    // Runs and parses "<metric> <value>\n".
    double value_of(const std::string& args, const std::string& metric) {
        const ProcessResult r = run(args);
        EXPECT_EQ(r.code, 0) << r.err;
        std::istringstream s(r.out);
        std::string name, value, rest;
        s >> name >> value;
        EXPECT_EQ(name, metric) << r.out;
        EXPECT_FALSE(s >> rest) << "more than one line: " << r.out;
        EXPECT_TRUE(r.err.empty()) << r.err;
        return value == "inf" ? INFINITY : std::stod(value);
    }

    // A failing run: non-zero exit, nothing on stdout, exactly one line on stderr that contains every needle.
    // (Each run of the binary costs ~0.3 s of start-up here, so the cases below are kept few.)
    void expect_error(const std::string& args, const std::vector<std::string>& needles) {
        const ProcessResult r = run(args);
        EXPECT_NE(r.code, 0) << r.out;
        EXPECT_TRUE(r.out.empty()) << r.out;
        ASSERT_FALSE(r.err.empty());
        EXPECT_EQ(r.err.back(), '\n') << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
        for (const std::string& needle : needles)
            EXPECT_NE(r.err.find(needle), std::string::npos) << "'" << needle << "' not in: " << r.err;
    }

    fs::path dir_;
};

TEST_F(DistanceCli, EmdOnEqualMassIsTheCdfL1) {
    const Hist a{1, 2, 0, 1, 0, 3}, b{0, 1, 2, 1, 3, 0};
    // Cumulative sums 1,3,3,4,4,7 and 0,1,3,4,7,7: sum |diff| = 1+2+0+0+3 = 6, over the mass 7.
    const std::string A = write_hist("a.json", {a}), B = write_hist("b.json", {b});
    for (const char* solver : {"auto", "simplex"})
        EXPECT_NEAR(value_of(quote(A) + " " + quote(B) + " --solver " + solver, "emd"), 6.0 / 7.0, 1e-9) << solver;
    EXPECT_NEAR(value_of(quote(B) + " " + quote(A) + " --solver fast", "emd"), 6.0 / 7.0, 1e-9);
}

TEST_F(DistanceCli, EmdOnUnequalMassMatchesTheHandValue) {
    // 1 unit at bin 2 into {bin 0: 5, bin 3: 0.5}: 0.5 travels 1 bin, 0.5 travels 2 bins.
    const std::string A = write_hist("a.json", {{0, 0, 1, 0}}), B = write_hist("b.json", {{5, 0, 0, 0.5}});
    EXPECT_NEAR(value_of(quote(A) + " " + quote(B), "emd"), 1.5, 1e-12);
    EXPECT_NEAR(value_of(quote(B) + " " + quote(A) + " --solver simplex --init northwest", "emd"), 1.5, 1e-12);
}

TEST_F(DistanceCli, OtherMetricsByClosedForm) {
    const Hist h{1, 0, 2, 1}, k{0, 1, 1, 2};
    const std::string A = write_hist("a.json", {h}), B = write_hist("b.json", {k});
    const std::string ab = quote(A) + " " + quote(B);
    EXPECT_NEAR(value_of(ab + " --metric l1", "l1"), 4.0, 1e-12);
    EXPECT_NEAR(value_of(ab + " --metric l2", "l2"), 2.0, 1e-12);
    EXPECT_NEAR(value_of(ab + " --metric lp:3", "lp:3"), std::cbrt(4.0), 1e-9);
    EXPECT_NEAR(value_of(ab + " --metric intersection", "intersection"), 0.5, 1e-12);  // 1 - (0+0+1+1)/4
    EXPECT_NEAR(value_of(ab + " --metric match", "match"), 2.0, 1e-12);                // 1,1,3,4 vs 0,1,2,4
    double q = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) q += (h[i] - k[i]) * (h[j] - k[j]) * (1.0 - std::abs(i - j) / 3.0);
    EXPECT_NEAR(value_of(ab + " --metric quadratic", "quadratic"), std::sqrt(q), 1e-9);
}

// `--json -`: standard output is the JSON alone (it began with the "emd 3" line, which no JSON parser reads).
TEST_F(DistanceCli, JsonToStandardOutputIsJsonAlone) {
    const std::string A = write_hist("a.json", {{1, 0, 0, 0}}), B = write_hist("b.json", {{0, 0, 0, 1}});
    const ProcessResult r = run(quote(A) + " " + quote(B) + " --json -");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << r.out;
    EXPECT_NEAR(j.at("distance").get<double>(), 3.0, 1e-12);
    EXPECT_NE(r.err.find("emd 3\n"), std::string::npos) << r.err;
}

TEST_F(DistanceCli, JsonOutputHasEveryField) {
    const std::string A = write_hist("a.json", {{1, 0, 0, 0}}), B = write_hist("b.json", {{0, 0, 0, 1}});
    const std::string out = path("out.json");
    EXPECT_NEAR(value_of(quote(A) + " " + quote(B) + " --json " + quote(out), "emd"), 3.0, 1e-12);
    const nlohmann::json j = nlohmann::json::parse(test::read_file(out));
    EXPECT_EQ(j.at("metric"), "emd");
    EXPECT_EQ(j.at("solver"), "cdf");
    EXPECT_NEAR(j.at("distance").get<double>(), 3.0, 1e-12);
    EXPECT_EQ(j.at("view"), 0);
    EXPECT_EQ(j.at("field"), "visibility");
    EXPECT_EQ(j.at("a"), A);
    EXPECT_EQ(j.at("b"), B);
    EXPECT_EQ(j.at("bins"), 4);
    EXPECT_FALSE(j.contains("infinite"));

    // Unequal masses: the partial fast path; another metric: solver "-".
    const std::string C = write_hist("c.json", {{0, 0, 0, 2}});
    value_of(quote(A) + " " + quote(C) + " --json " + quote(out), "emd");
    EXPECT_EQ(nlohmann::json::parse(test::read_file(out)).at("solver"), "line-partial");
    value_of(quote(A) + " " + quote(C) + " --metric l1 --json " + quote(out), "l1");
    const nlohmann::json l1 = nlohmann::json::parse(test::read_file(out));
    EXPECT_EQ(l1.at("solver"), "-");
    EXPECT_EQ(l1.at("metric"), "l1");
    EXPECT_NEAR(l1.at("distance").get<double>(), 3.0, 1e-12);
}

TEST_F(DistanceCli, OneEmptyHistogramIsInfiniteAndJsonSaysSo) {
    const std::string A = write_hist("a.json", {{0, 0, 0}}), B = write_hist("b.json", {{0, 1, 0}});
    const std::string out = path("out.json");
    EXPECT_TRUE(std::isinf(value_of(quote(A) + " " + quote(B) + " --json " + quote(out), "emd")));
    const nlohmann::json j = nlohmann::json::parse(test::read_file(out));
    EXPECT_TRUE(j.at("distance").is_null());
    EXPECT_EQ(j.at("infinite"), true);
    EXPECT_EQ(j.at("solver"), "empty");
    EXPECT_NEAR(value_of(quote(A) + " " + quote(A), "emd"), 0.0, 0.0);  // both empty
}

TEST_F(DistanceCli, ViewAndFieldSelectTheHistogram) {
    // View 0 identical, view 1 moved by 2 bins; visibility_sum of view 1 moved by 1 bin.
    const std::string A = write_hist("a.json", {{1, 0, 0, 0}, {0, 1, 0, 0}}, {{2, 0, 0, 0}, {0, 4, 0, 0}});
    const std::string B = write_hist("b.json", {{1, 0, 0, 0}, {0, 0, 0, 1}}, {{2, 0, 0, 0}, {0, 0, 4, 0}});
    const std::string ab = quote(A) + " " + quote(B);
    EXPECT_NEAR(value_of(ab, "emd"), 0.0, 1e-12);
    EXPECT_NEAR(value_of(ab + " --view 1", "emd"), 2.0, 1e-12);
    EXPECT_NEAR(value_of(ab + " --view 1 --field visibility_sum", "emd"), 1.0, 1e-12);
    EXPECT_NEAR(value_of(ab + " --view 1 --field visibility_sum --metric l1", "l1"), 8.0, 1e-12);
    const std::string out = path("out.json");
    value_of(ab + " --view 1 --field visibility_sum --json " + quote(out), "emd");
    const nlohmann::json j = nlohmann::json::parse(test::read_file(out));
    EXPECT_EQ(j.at("view"), 1);
    EXPECT_EQ(j.at("field"), "visibility_sum");
}

TEST_F(DistanceCli, MissingFileFailsNamingIt) {
    const std::string B = write_hist("b.json", {{0, 1}});
    const std::string missing = path("no-such-file.json");
    expect_error(quote(missing) + " " + quote(B), {missing});
    expect_error(quote(B) + " " + quote(missing), {missing, "cannot open"});
}

TEST_F(DistanceCli, BadValuesFailNamingTheFile) {
    // JSON has no NaN: a negative value, a number that overflows a double, and "NaN" (not JSON at all).
    const std::string ok = write_hist("ok.json", {{1, 2, 3}});
    const std::string neg = write_raw("neg.json", R"({"views":[{"visibility":[1,-2,3],"count":[1,1,1]}]})");
    expect_error(quote(ok) + " " + quote(neg), {neg, "negative"});
    const std::string huge = write_raw("huge.json", R"({"views":[{"visibility":[1,1e400,3]}]})");
    expect_error(quote(huge) + " " + quote(ok), {huge, "overflow"});
    const std::string nan = write_raw("nan.json", R"({"views":[{"visibility":[1,NaN,3]}]})");
    expect_error(quote(ok) + " " + quote(nan), {nan});
    const std::string negsum =
        write_raw("negsum.json", R"({"views":[{"visibility":[1,2,3],"visibility_sum":[1,-1,1]}]})");
    expect_error(quote(ok) + " " + quote(negsum) + " --field visibility_sum", {negsum, "visibility_sum"});
    const std::string notjson = write_raw("broken.json", "{\"views\": [");
    expect_error(quote(notjson) + " " + quote(ok), {notjson, "not valid JSON"});
}

TEST_F(DistanceCli, MismatchedBinCountsFailNamingBothFiles) {
    const std::string A = write_hist("a.json", {{1, 2, 3}}), B = write_hist("b.json", {{1, 2, 3, 4}});
    expect_error(quote(A) + " " + quote(B) + " --metric l1", {A, B, "different bin counts"});
}

TEST_F(DistanceCli, ViewOutOfRangeFailsNamingTheFile) {
    const std::string A = write_hist("a.json", {{1, 2}, {2, 1}}), B = write_hist("b.json", {{1, 2}});
    expect_error(quote(A) + " " + quote(B) + " --view 1", {B, "out of range"});  // B has one view
    expect_error(quote(A) + " " + quote(B) + " --view 5", {A, "--view 5"});
}

TEST_F(DistanceCli, BadOptionsFail) {
    const std::string A = write_hist("a.json", {{1, 2}}), B = write_hist("b.json", {{2, 1}});
    const std::string ab = quote(A) + " " + quote(B);
    expect_error(ab + " --metric cosine", {"cosine"});
    expect_error(ab + " --field count", {"--field"});
    expect_error(quote(A), {"B"});  // the second file is required
}

TEST_F(DistanceCli, EmdHatByClosedFormWithGradientInJson) {
    // 1 unit at bin 2 into {bin 0: 5, bin 3: 0.5}: transport 1.5 (as for emd, not divided by the flow 1), plus
    // alpha (B-1) |1 - 5.5| = 13.5 with alpha = 1, 6.75 with alpha = 0.5.
    const std::string A = write_hist("a.json", {{0, 0, 1, 0}}), B = write_hist("b.json", {{5, 0, 0, 0.5}});
    const std::string out = path("hat.json");
    EXPECT_NEAR(value_of(quote(A) + " " + quote(B) + " --metric emd-hat --json " + quote(out), "emd-hat"), 15.0, 1e-12);
    EXPECT_NEAR(value_of(quote(B) + " " + quote(A) + " --metric emd-hat --solver simplex", "emd-hat"), 15.0, 1e-12);
    EXPECT_NEAR(value_of(quote(A) + " " + quote(B) + " --metric emd-hat:0.5", "emd-hat:0.5"), 8.25, 1e-12);
    const nlohmann::json j = nlohmann::json::parse(test::read_file(out));
    EXPECT_EQ(j.at("metric"), "emd-hat");
    EXPECT_EQ(j.at("solver"), "line-partial");
    // Dual certificate: sum a grad_a + sum b grad_b is the value.
    const Hist ga = j.at("gradient").at("a").get<Hist>(), gb = j.at("gradient").at("b").get<Hist>();
    ASSERT_EQ(ga.size(), 4u);
    EXPECT_NEAR(1 * ga[2] + 5 * gb[0] + 0.5 * gb[3], 15.0, 1e-12);
    expect_error(quote(A) + " " + quote(B) + " --metric emd-hat:0.2", {"emd-hat:ALPHA", "0.5"});
}

}  // namespace
}  // namespace vh

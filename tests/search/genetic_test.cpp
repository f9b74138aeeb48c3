// The GA on the layered scene with a known answer, its determinism, its report and file, and bad options.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "render/histogram_engine.hpp"
#include "search/genetic.hpp"
#include "search/search.hpp"
#include "search/search_report.hpp"
#include "search/search_scene.hpp"
#include "support/cl_fixture.hpp"

namespace vh {
namespace {

// The goal is the histogram of a known TF: 0.02 everywhere, 0.3 on layer B's entries (7 and 8).
SearchRequest known_answer_request() {
    SearchRequest q;
    q.method = SearchMethod::Genetic;
    q.settings = test::layered_settings();
    q.start = test::constant_table(16, 0.1);
    q.interval = test::layer_b();
    q.ga.seed = 7;
    return q;
}

std::vector<double> known_goal(HistogramEngine& engine, const HistogramSettings& settings) {
    TfTable answer = test::constant_table(16, 0.02);
    answer.alpha[7] = answer.alpha[8] = 0.3;
    return engine.compute(answer, settings, {View{}}).front().visibility;
}

TEST(GeneticTest, KnownAnswerIsApproachedWithTheDefaults) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q = known_answer_request();
    q.goal = known_goal(engine, q.settings);
    const SearchOutcome o = run_search(engine, q);
    std::printf("ga: distance %.6g -> %.6g (best ever %.6g), increase %.4g of %.4g, %llu evaluations, %.2f s\n",
                o.start_distance, o.result_distance, o.ga->best_ever.distance, o.increase_reached.value_or(-1),
                o.increase_asked.value_or(-1), static_cast<unsigned long long>(o.evaluations), o.wall_seconds);
    EXPECT_EQ(o.evaluations, 1u + 60u * 20u);
    ASSERT_EQ(o.generations.size(), 20u);
    EXPECT_GT(o.start_distance, 0.5);
    // Measured: 2.2266 -> 0.0746, increase 6.07 of 6.25 (seed 7).
    EXPECT_LT(o.result_distance, 0.05 * o.start_distance);
    EXPECT_LE(o.generations.back().best, o.generations.front().best);
    EXPECT_EQ(o.generations.back().best, o.result_distance);
    EXPECT_LE(o.ga->best_ever.distance, o.result_distance);
    for (const GaGeneration& g : o.generations) EXPECT_LE(g.best, g.mean);
    // The answer's increase on B is (1 - 0.7^20) 0.98^20 / (0.9^20 (1 - 0.9^20)); the GA gets within 8 %.
    const double answer = (1 - std::pow(0.7, 20)) * std::pow(0.98, 20) / (std::pow(0.9, 20) * (1 - std::pow(0.9, 20)));
    EXPECT_NEAR(*o.increase_asked, answer, 1e-9 * answer);
    EXPECT_NEAR(*o.increase_reached, answer, 0.08 * answer);
}

TEST(GeneticTest, TwoPointCrossoverAndOtherMetricsAlsoLowerTheDistance) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q = known_answer_request();
    q.goal = known_goal(engine, q.settings);
    q.ga.crossover = Crossover::TwoPoint;
    q.ga.generations = 10;
    parse_metric("l1", q.ga.metric);
    const SearchOutcome o = run_search(engine, q);
    std::printf("ga two-point l1: distance %.6g -> %.6g\n", o.start_distance, o.result_distance);
    EXPECT_EQ(o.evaluations, 1u + 60u * 10u);
    EXPECT_LT(o.result_distance, 0.1 * o.start_distance);  // measured 0.0560 -> 0.0019
}

TEST(GeneticTest, SameSeedGivesAnIdenticalResultFile) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q = known_answer_request();
    q.amount = {GoalKind::Scale, 2.0};
    q.ga.generations = 5;
    auto file_text = [&](std::uint64_t seed) {
        q.ga.seed = seed;
        return tf_table_json(run_search(engine, q).result, TransferFunction{}).dump(1);
    };
    const std::string a = file_text(11), b = file_text(11), c = file_text(12);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    EXPECT_GT(a.size(), 200u);
}

TEST(GeneticTest, RunGeneticUsesTheEvaluatorAndSeedOnly) {
    // A pure function as the "renderer": M = the table itself, goal = a step. Checks the GA without OpenCL too.
    const int n = 16;
    std::vector<double> goal(n, 0.1);
    for (int i = 8; i < n; ++i) goal[static_cast<std::size_t>(i)] = 0.6;
    EvaluateFn identity = [](const std::vector<TfTable>& tables) {
        std::vector<std::vector<double>> out;
        for (const TfTable& t : tables) out.push_back(t.alpha);
        return out;
    };
    GaOptions options;
    options.seed = 3;
    const GaResult r1 = run_genetic(test::constant_table(n, 0.3), goal, {0.5, 1.0}, 2.0, options, identity);
    const GaResult r2 = run_genetic(test::constant_table(n, 0.3), goal, {0.5, 1.0}, 2.0, options, identity);
    EXPECT_EQ(r1.result.table.alpha, r2.result.table.alpha);
    EXPECT_EQ(r1.evaluations, 1200u);
    const double start = distance(test::constant_table(n, 0.3).alpha, goal);
    EXPECT_LT(r1.result.distance, 0.2 * start);
    // An elite of 2 never loses the best: each generation's best is at most the one before.
    options.elite = 2;
    const GaResult r3 = run_genetic(test::constant_table(n, 0.3), goal, {0.5, 1.0}, 2.0, options, identity);
    for (std::size_t g = 1; g < r3.generations.size(); ++g) EXPECT_LE(r3.generations[g].best, r3.generations[g - 1].best);
    EXPECT_EQ(r3.result.distance, r3.best_ever.distance);
}

TEST(GeneticTest, BadOptionsAreRejectedClearly) {
    auto message = [](GaOptions o, int entries = 256) {
        try {
            validate(o, entries);
        } catch (const UsageError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    GaOptions o;
    EXPECT_EQ(message(o), "");
    o.population = 7;
    EXPECT_NE(message(o).find("--population must be even"), std::string::npos);
    o = {};
    o.population = 2;
    EXPECT_NE(message(o).find("--population"), std::string::npos);
    o = {};
    o.excluded = 59;
    EXPECT_NE(message(o).find("--excluded"), std::string::npos);
    o = {};
    o.excluded = -1;
    EXPECT_NE(message(o).find("--excluded"), std::string::npos);
    o = {};
    o.generations = 0;
    EXPECT_NE(message(o).find("--generations"), std::string::npos);
    o = {};
    o.p_c = 1.5;
    EXPECT_NE(message(o).find("--p-c"), std::string::npos);
    o = {};
    o.p_m = -0.1;
    EXPECT_NE(message(o).find("--p-m"), std::string::npos);
    o = {};
    o.p_m = NAN;
    EXPECT_NE(message(o).find("--p-m"), std::string::npos);
    o = {};
    o.intervals = 300;
    EXPECT_NE(message(o).find("--intervals"), std::string::npos);
    o = {};
    o.random_share = 2;
    EXPECT_NE(message(o).find("--random-share"), std::string::npos);
    o = {};
    o.elite = 61;
    EXPECT_NE(message(o).find("--elite"), std::string::npos);
    EXPECT_THROW(parse_crossover("three-point"), UsageError);
    EXPECT_EQ(parse_crossover("two-point"), Crossover::TwoPoint);
    EXPECT_THROW(parse_search_method("annealing"), UsageError);

    // run_search refuses a goal with other bins and a 2D start.
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q = known_answer_request();
    q.goal = std::vector<double>(5, 0.1);
    EXPECT_THROW(run_search(engine, q), UsageError);
    q.goal.reset();
    q.start.rows = 2;
    q.start.row_kind = TfRows::PerSlice;
    q.start.alpha.resize(32, 0.1);
    EXPECT_THROW(run_search(engine, q), UsageError);
}

TEST(SearchReportTest, ReportAndTableFilesHoldWhatTheyShould) {
    const Volume volume = test::layered_volume();
    HistogramEngine engine(test::runtime(), volume);
    SearchRequest q = known_answer_request();
    q.method = SearchMethod::Heuristic;
    q.amount = {GoalKind::Scale, 2.0};
    const SearchOutcome o = run_search(engine, q);
    const nlohmann::json r = to_json(make_report(q, o, engine));
    for (const char* key : {"method", "seed", "settings", "start", "goal", "result", "interval", "increase_asked",
                            "increase_reached", "evaluations", "wall_seconds", "generations"})
        EXPECT_TRUE(r.contains(key)) << key;
    EXPECT_EQ(r["method"], "heuristic");
    EXPECT_EQ(r["result"]["histogram"].size(), 8u);
    EXPECT_DOUBLE_EQ(r["result"]["distance"].get<double>(), o.result_distance);
    EXPECT_DOUBLE_EQ(r["increase_asked"].get<double>(), 2.0);

    // The 2D table round-trips exactly through the file, and its "opacity" is the deepest row.
    const auto dir = test::temp_dir("search");
    const std::string path = (dir / "result.tf.json").string();
    write_tf_table_file(o.result, TransferFunction{}, path);
    const TfTable back = read_tf_table_file(path, 16, 40, 216);
    EXPECT_EQ(back.rows, o.result.rows);
    EXPECT_EQ(back.row_kind, TfRows::PerSlice);
    EXPECT_EQ(back.alpha, o.result.alpha);
    const TfTable deepest = sample_table(read_transfer_function(path), 16, 40, 216);
    for (int i = 0; i < 16; ++i) EXPECT_DOUBLE_EQ(deepest.alpha[static_cast<std::size_t>(i)], o.result.at(o.result.rows - 1, i));
    EXPECT_THROW(read_tf_table_file(path, 32, 40, 216), UsageError);
    test::write_file(dir / "bad.tf.json",
                     R"({"opacity": [[0, 0], [1, 1]], "table": {"entries": 2, "rows": 1, "alpha": [[0.1, 1.5]]}})");
    EXPECT_THROW(read_tf_table_file((dir / "bad.tf.json").string(), 2, 0, 1), InputError);
}

}  // namespace
}  // namespace vh

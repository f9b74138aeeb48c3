// The histogram settings table (include/vishist/histogram_settings.def): the engine's defaults equal the table's,
// names, options and checks follow the rows, and every file setting round-trips through the histogram file.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "core/error.hpp"
#include "core/histogram_settings.hpp"
#include "io/histogram_json.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

std::string usage_error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

TEST(HistogramSettingsTable, EngineDefaultsAreTheTablesDefaults) {
    const HistogramSettings defaults;
    for (const HistogramSetting& row : histogram_settings()) EXPECT_EQ(row.get(defaults), row.default_value) << row.name;
}

TEST(HistogramSettingsTable, NamesAreUniqueAndOptionsSpellThem) {
    std::set<std::string> names;
    for (const HistogramSetting& row : histogram_settings()) {
        EXPECT_TRUE(names.insert(row.name).second) << row.name;
        std::string option = "--" + row.name;
        for (char& c : option)
            if (c == '_') c = '-';
        EXPECT_EQ(row.option, option);
        EXPECT_FALSE(row.help.empty()) << row.name;
        EXPECT_EQ(row.help.find("{choices}"), std::string::npos) << row.name;
    }
    EXPECT_EQ(histogram_setting("tf_entries").option, "--tf-entries");
    EXPECT_EQ(histogram_setting("interpolation").help, "Sampling: trilinear or nearest");
    EXPECT_EQ(usage_error_of([] { histogram_setting("binz"); }).rfind("unknown setting 'binz' (known: bins, ", 0), 0u);
}

TEST(HistogramSettingsTable, EveryChoiceRoundTripsThroughItsEnum) {
    for (const HistogramSetting& row : histogram_settings()) {
        if (row.rule.kind != SettingKind::Choice) continue;
        ASSERT_FALSE(row.rule.choices.empty()) << row.name;
        EXPECT_NO_THROW(row.choice_index(std::get<std::string>(row.default_value))) << row.name;
        for (const std::string& name : row.rule.choices) {
            HistogramSettings s;
            row.set(s, name);
            EXPECT_EQ(row.get(s), SettingValue(name)) << row.name;
        }
    }
    for (const std::string& name : interpolation_names()) EXPECT_EQ(to_string(parse_interpolation(name)), name);
    EXPECT_EQ(usage_error_of([] { parse_interpolation("cubic"); }),
              "--interpolation must be trilinear or nearest, not 'cubic'");
}

TEST(HistogramSettingsTable, ValidateNamesTheOptionAndTheRule) {
    const auto error_with = [](const std::function<void(HistogramSettings&)>& change) {
        HistogramSettings s;
        change(s);
        return usage_error_of([&] { validate(s); });
    };
    EXPECT_EQ(error_with([](HistogramSettings&) {}), "");
    EXPECT_EQ(error_with([](HistogramSettings& s) { s.bins = 0; }), "--bins must be in 1..65536, got 0");
    EXPECT_EQ(error_with([](HistogramSettings& s) { s.tf_entries = 65537; }), "--tf-entries must be in 1..65536, got 65537");
    EXPECT_EQ(error_with([](HistogramSettings& s) { s.step = 0.0; }),
              "--step must be a number in [0.0001, 10000], got 0");
    EXPECT_EQ(error_with([](HistogramSettings& s) { s.ray_spacing = std::nan(""); }).rfind("--ray-spacing must be", 0), 0u);
    EXPECT_EQ(error_with([](HistogramSettings& s) { s.ert = 1.5; }), "--ert must be a number in [0, 1], got 1.5");
    EXPECT_EQ(error_with([](HistogramSettings& s) { s.range = std::pair{5.0, 1.0}; }), "--range LO HI needs finite LO <= HI");
    EXPECT_EQ(error_with([](HistogramSettings& s) { s.range = std::pair{1.0, 1.0}; }), "");
}

// Values other than the defaults, for every row that the histogram file records.
HistogramSettings unusual_settings() {
    HistogramSettings s;
    s.bins = 7;
    s.tf_entries = 100;
    s.step = 0.375;
    s.ray_spacing = 2.5;
    s.ert = 0.125;
    s.interpolation = Interpolation::Nearest;
    return s;
}

TEST(HistogramSettingsTable, FileSettingsRoundTripThroughTheHistogramFile) {
    HistogramRun run;
    run.dims = {2, 2, 2};
    run.settings = unusual_settings();
    run.views.push_back({{0, 0}, {0.5}, {1.0}, {2}, 0.0, 0, 0.0});
    const nlohmann::json doc = to_json(run);
    const HistogramRun back = histogram_run_from_json(doc, "t.json");
    for (const HistogramSetting& row : histogram_settings()) {
        if (!row.in_file()) {
            EXPECT_FALSE(doc.at("settings").contains(row.name)) << row.name;
            continue;
        }
        EXPECT_NE(row.get(run.settings), row.default_value) << row.name << ": pick a value other than the default";
        EXPECT_EQ(row.get(back.settings), row.get(run.settings)) << row.name;
    }
    // A key the file leaves out keeps its default; a bad name is an error naming the file and the option.
    nlohmann::json sparse = doc;
    sparse["settings"].erase("interpolation");
    EXPECT_EQ(histogram_run_from_json(sparse, "t.json").settings.interpolation, Interpolation::Trilinear);
    nlohmann::json bad = doc;
    bad["settings"]["interpolation"] = "cubic";
    try {
        histogram_run_from_json(bad, "t.json");
        ADD_FAILURE() << "a bad interpolation was read";
    } catch (const InputError& e) {
        EXPECT_STREQ(e.what(), "t.json: --interpolation must be trilinear or nearest, not 'cubic'");
    }
}

}  // namespace
}  // namespace vh

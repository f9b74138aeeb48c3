// The API's histogram settings against the table (vishist/histogram_settings.def): the same defaults, every field
// carried both ways, and the CLI's messages for bad values.
#include <gtest/gtest.h>

#include "api/conversions.hpp"

namespace {

using vishist::detail::from_internal;
using vishist::detail::to_internal;

TEST(ApiSettings, EveryDefaultIsTheTablesDefault) {
    const vishist::HistogramSettings api;
#define VISHIST_SETTING(NAME, ...)                                                       \
    EXPECT_EQ(vh::setting_value(vh::histogram_setting(#NAME), api.NAME),                \
              vh::histogram_setting(#NAME).default_value) << #NAME;
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
    const vh::HistogramSettings engine = to_internal(api);
    for (const vh::HistogramSetting& row : vh::histogram_settings())
        EXPECT_EQ(row.get(engine), row.default_value) << row.name;
}

TEST(ApiSettings, EveryFieldCrossesToTheEngineAndBack) {
    vishist::HistogramSettings api;
    api.bins = 7;
    api.tf_entries = 100;
    api.step = 0.375;
    api.ray_spacing = 2.5;
    api.ert = 0.125;
    api.interpolation = "nearest";
    api.range = std::pair{-3.0, 9.5};
    api.precision = vishist::Precision::Float;
    api.run_cache = true;
    const vh::HistogramSettings engine = to_internal(api);
    EXPECT_EQ(engine.interpolation, vh::Interpolation::Nearest);
    EXPECT_EQ(engine.precision, vh::Precision::Float);
    const vishist::HistogramSettings back = from_internal(engine);
#define VISHIST_SETTING(NAME, ...)                                                        \
    EXPECT_EQ(back.NAME, api.NAME) << #NAME;                                             \
    EXPECT_NE(vh::setting_value(vh::histogram_setting(#NAME), api.NAME),                  \
              vh::histogram_setting(#NAME).default_value) << #NAME << ": pick a value other than the default";
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
}

TEST(ApiSettings, BadValuesGiveTheCliMessages) {
    const auto message = [](const vishist::HistogramSettings& s) {
        try {
            to_internal(s);
        } catch (const vh::UsageError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    vishist::HistogramSettings s;
    s.interpolation = "cubic";
    EXPECT_EQ(message(s), "--interpolation must be trilinear or nearest, not 'cubic'");
    s = {};
    s.bins = 0;
    EXPECT_EQ(message(s), "--bins must be in 1..65536, got 0");
    s = {};
    s.range = std::pair{2.0, 1.0};
    EXPECT_EQ(message(s), "--range LO HI needs finite LO <= HI");
    EXPECT_EQ(vishist::to_string(vishist::Precision::Float), "float");
    EXPECT_EQ(vishist::parse_precision("double"), vishist::Precision::Double);
    EXPECT_THROW(vishist::parse_precision("half"), vishist::Error);
}

}  // namespace

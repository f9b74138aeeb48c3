// The table of histogram settings, built from include/vishist/histogram_settings.def, and the checks it drives.
#include "core/histogram_settings.hpp"

#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace vh {

namespace {

// The RULE column's words (histogram_settings.def).
namespace setting_rules {

SettingRule integer(std::int64_t lo, std::int64_t hi) {
    return {SettingKind::Integer, static_cast<double>(lo), static_cast<double>(hi), false, {}};
}
SettingRule real(double lo, double hi) { return {SettingKind::Real, lo, hi, false, {}}; }
SettingRule length(double lo, double hi) { return {SettingKind::Real, lo, hi, true, {}}; }
template <class... Names>
SettingRule choice(Names... names) {
    return {SettingKind::Choice, 0.0, 0.0, false, {std::string(names)...}};
}
SettingRule value_range() { return {SettingKind::ValueRange, 0.0, 0.0, false, {}}; }
SettingRule flag() { return {SettingKind::Flag, 0.0, 0.0, false, {}}; }

}  // namespace setting_rules

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// One row: `member` is the engine's field; `fallback` the DEFAULT column (a choice's default by name).
template <class Field, class Default>
HistogramSetting make_setting(const char* name, Field HistogramSettings::*member, const Default& fallback,
                              SettingRule rule, unsigned use, const char* help) {
    HistogramSetting row;
    row.name = name;
    row.option = "--" + row.name;
    for (char& c : row.option)
        if (c == '_') c = '-';
    row.rule = std::move(rule);
    row.use = use;
    row.help = help;
    if (const std::size_t at = row.help.find("{choices}"); at != std::string::npos)
        row.help.replace(at, 9, row.choices_text());
    const HistogramSetting meta = row;  // what the accessors need of the row
    if constexpr (std::is_enum_v<Field> && std::is_convertible_v<Default, std::string>)
        row.default_value = std::string(fallback);
    else
        row.default_value = setting_value(meta, Field(fallback));
    row.get = [member, meta](const HistogramSettings& s) { return setting_value(meta, s.*member); };
    row.set = [member, meta](HistogramSettings& s, const SettingValue& v) { s.*member = field_value<Field>(meta, v); };
    return row;
}

}  // namespace

void HistogramSetting::check(const SettingValue& value) const {
    switch (rule.kind) {
        case SettingKind::Integer: {
            const std::int64_t v = std::get<std::int64_t>(value);
            if (static_cast<double>(v) < rule.lo || static_cast<double>(v) > rule.hi)
                throw UsageError(option + " must be in " + number_text(rule.lo) + ".." + number_text(rule.hi) +
                                 ", got " + std::to_string(v));
            return;
        }
        case SettingKind::Real: {
            const double v = std::get<double>(value);
            if (!std::isfinite(v) || v < rule.lo || v > rule.hi)
                throw UsageError(option + " must be a number in [" + number_text(rule.lo) + ", " + number_text(rule.hi) +
                                 "], got " + number_text(v));
            return;
        }
        case SettingKind::Choice: choice_index(std::get<std::string>(value)); return;
        case SettingKind::ValueRange: {
            const ValueRange& r = std::get<ValueRange>(value);
            if (r && (!std::isfinite(r->first) || !std::isfinite(r->second) || r->second < r->first))
                throw UsageError(option + " LO HI needs finite LO <= HI");
            return;
        }
        case SettingKind::Flag: return;
    }
}

std::size_t HistogramSetting::choice_index(const std::string& choice) const {
    for (std::size_t i = 0; i < rule.choices.size(); ++i)
        if (rule.choices[i] == choice) return i;
    throw UsageError(option + " must be " + choices_text() + ", not '" + choice + "'");
}

std::string HistogramSetting::choices_text() const {
    std::string out;
    for (std::size_t i = 0; i < rule.choices.size(); ++i)
        out += (i == 0 ? "" : i + 1 == rule.choices.size() ? " or " : ", ") + rule.choices[i];
    return out;
}

const std::vector<HistogramSetting>& histogram_settings() {
    using namespace setting_rules;
    static const std::vector<HistogramSetting> table = {
#define VISHIST_SETTING(NAME, TYPE, DEFAULT, RULE, USE, HELP) \
    make_setting(#NAME, &HistogramSettings::NAME, DEFAULT, RULE, USE, HELP),
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
    };
    return table;
}

const HistogramSetting& histogram_setting(const std::string& name) {
    for (const HistogramSetting& row : histogram_settings())
        if (row.name == name) return row;
    throw UsageError("unknown setting '" + name + "' (known: " + histogram_setting_names() + ")");
}

std::string histogram_setting_names() {
    std::string out;
    for (const HistogramSetting& row : histogram_settings()) out += (out.empty() ? "" : ", ") + row.name;
    return out;
}

void validate(const HistogramSettings& settings) {
    for (const HistogramSetting& row : histogram_settings()) row.check(row.get(settings));
}

std::string to_string(Interpolation interpolation) {
    return std::get<std::string>(histogram_setting("interpolation").get(HistogramSettings{.interpolation = interpolation}));
}

Interpolation parse_interpolation(const std::string& name) {
    return static_cast<Interpolation>(histogram_setting("interpolation").choice_index(name));
}

std::vector<std::string> interpolation_names() { return histogram_setting("interpolation").rule.choices; }

std::string interpolation_choices() { return histogram_setting("interpolation").choices_text(); }

}  // namespace vh

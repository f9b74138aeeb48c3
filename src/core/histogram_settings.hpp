// The histogram settings: the engine's struct and the one table of them (include/vishist/histogram_settings.def),
// which the CLI options and --help, validation, the histogram file, the API and Python read.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace vh {

// Sampling modes (docs/semantics.md, Sampling); their names are the "interpolation" row's choices, in this order.
// A new mode is one value here, its name in that row, and its sampling in kernels/vh_sampling.h,
// cl/kernel_config.cpp (its -D define) and render/cpu_reference.cpp.
enum class Interpolation { Trilinear, Nearest };
// Accumulation precision of T and visibility on the device ("precision" row): KernelConfig::double_accumulation.
enum class Precision { Double, Float };

using ValueRange = std::optional<std::pair<double, double>>;  // [lo, hi]; none: the volume's min and max

// One field per row of histogram_settings.def, with the row's default (tests/core/histogram_settings_test.cpp).
struct HistogramSettings {
    int bins = 32;
    int tf_entries = 256;
    double step = 1.0;         // in units of min spacing
    double ray_spacing = 1.0;  // in units of min spacing
    double ert = 0.0;          // early-ray-termination threshold on T; 0 = off
    Interpolation interpolation = Interpolation::Trilinear;
    ValueRange range;                          // value range [lo, hi]; default min/max of the volume
    Precision precision = Precision::Double;   // read where the engine is configured (the front ends)
    bool run_cache = false;                    // the API's re-evaluation through run caches (api/session.cpp)
};

// A setting's value, whatever its type: integers as int64, choices by name.
using SettingValue = std::variant<std::int64_t, double, bool, std::string, ValueRange>;

enum class SettingKind { Integer, Real, Choice, ValueRange, Flag };

// The RULE column: what values a setting takes.
struct SettingRule {
    SettingKind kind = SettingKind::Flag;
    double lo = 0.0, hi = 0.0;          // Integer and Real: [lo, hi]
    bool any_positive_in_files = false;  // Real (a length): a histogram file may hold any positive value
    std::vector<std::string> choices;   // Choice: the names, in the order of the engine's enum
};

// The USE column: where a setting appears beside the C++ and Python API.
inline constexpr unsigned kApiOnly = 0, kCli = 1, kFile = 2;

// One row of the table.
struct HistogramSetting {
    std::string name;    // field, Python keyword, histogram-file key
    std::string option;  // "--tf-entries": the CLI option, and the name error messages give
    SettingRule rule;
    unsigned use = kApiOnly;
    std::string help;  // "{choices}" replaced
    SettingValue default_value;
    std::function<SettingValue(const HistogramSettings&)> get;
    std::function<void(HistogramSettings&, const SettingValue&)> set;  // a choice's name is checked here

    bool on_cli() const { return (use & kCli) != 0; }
    bool in_file() const { return (use & kFile) != 0; }
    // Throws UsageError naming the option when `value` breaks the rule.
    void check(const SettingValue& value) const;
    // Choice: the position of `name` among the choices; throws UsageError ("--NAME must be a or b, not 'c'").
    std::size_t choice_index(const std::string& name) const;
    std::string choices_text() const;  // "a, b or c"
};

// A field's value as `row`'s SettingValue and back: an enum by its position among the row's choices (the names
// are checked), an integer as int64 (narrowed: check() the value first).
template <class Field>
SettingValue setting_value(const HistogramSetting& row, const Field& field) {
    if constexpr (std::is_enum_v<Field>) return row.rule.choices.at(static_cast<std::size_t>(field));
    else if constexpr (std::is_integral_v<Field> && !std::is_same_v<Field, bool>) return static_cast<std::int64_t>(field);
    else return field;
}
template <class Field>
Field field_value(const HistogramSetting& row, const SettingValue& value) {
    if constexpr (std::is_enum_v<Field>) return static_cast<Field>(row.choice_index(std::get<std::string>(value)));
    else if constexpr (std::is_integral_v<Field> && !std::is_same_v<Field, bool>)
        return static_cast<Field>(std::get<std::int64_t>(value));
    else return std::get<Field>(value);
}

// Every row, in the order of histogram_settings.def (the order of the CLI options).
const std::vector<HistogramSetting>& histogram_settings();
// The row named `name`; throws UsageError ("unknown setting 'x' (known: ...)").
const HistogramSetting& histogram_setting(const std::string& name);
// "bins, tf_entries, ...": every name, for messages.
std::string histogram_setting_names();

// Checks every field against its row; throws UsageError naming the option.
void validate(const HistogramSettings& settings);

std::string to_string(Interpolation interpolation);
Interpolation parse_interpolation(const std::string& name);  // throws UsageError naming --interpolation
std::vector<std::string> interpolation_names();                // in table order ("trilinear", "nearest")
std::string interpolation_choices();                           // for help text: "trilinear or nearest"

}  // namespace vh

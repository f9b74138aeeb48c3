// Checked conversions of numbers read from files: type, integrality and range, with one-line errors naming file and key.
#pragma once
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.hpp"

// Every float->integer conversion of a value that came from a file goes through checked_integer() (grep for it):
// the value must be finite, whole and inside [lo, hi] before the cast, so no cast can be undefined behaviour.
// Messages read "<file>: "<key>" is <value>, must be a whole number in [lo, hi]".
namespace vh {

namespace checked_detail {

inline std::string show(double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
}

template <std::integral Int>
std::string bounds(Int lo, Int hi) {
    return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

// 2^digits of Int as a double: the first value above Int's range (exactly representable).
template <std::integral Int>
double above_max() {
    return std::ldexp(1.0, std::numeric_limits<Int>::digits);
}

}  // namespace checked_detail

// A double that must be a whole number in [lo, hi] (Int's range is also enforced); throws InputError(file, ...).
template <std::integral Int>
Int checked_integer(double value, const std::string& file, const std::string& key, Int lo, Int hi) {
    const std::string rule = ", must be a whole number in " + checked_detail::bounds(lo, hi);
    if (!std::isfinite(value)) throw InputError(file, "\"" + key + "\" is NaN or infinite" + rule);
    if (value != std::floor(value)) throw InputError(file, "\"" + key + "\" is " + checked_detail::show(value) + rule);
    if (value < static_cast<double>(std::numeric_limits<Int>::min()) || value >= checked_detail::above_max<Int>())
        throw InputError(file, "\"" + key + "\" is " + checked_detail::show(value) + rule);
    const Int cast = static_cast<Int>(value);  // in Int's range and whole: exact
    if (cast < lo || cast > hi) throw InputError(file, "\"" + key + "\" is " + checked_detail::show(value) + rule);
    return cast;
}

// A JSON value that must be a number holding a whole number in [lo, hi]: integers are checked without going
// through double (so 2^63 + 1 is not rounded), floats with checked_integer(double).
template <std::integral Int>
Int checked_integer(const nlohmann::json& value, const std::string& file, const std::string& key, Int lo, Int hi) {
    const std::string rule = ", must be a whole number in " + checked_detail::bounds(lo, hi);
    if (value.is_number_unsigned()) {
        const auto v = value.get<std::uint64_t>();
        if (std::cmp_greater_equal(v, lo) && std::cmp_less_equal(v, hi)) return static_cast<Int>(v);
        throw InputError(file, "\"" + key + "\" is " + std::to_string(v) + rule);
    }
    if (value.is_number_integer()) {
        const auto v = value.get<std::int64_t>();
        if (std::cmp_greater_equal(v, lo) && std::cmp_less_equal(v, hi)) return static_cast<Int>(v);
        throw InputError(file, "\"" + key + "\" is " + std::to_string(v) + rule);
    }
    if (value.is_number_float()) return checked_integer<Int>(value.get<double>(), file, key, lo, hi);
    throw InputError(file, "\"" + key + "\" is " + std::string(value.type_name()) + ", not a number" + rule);
}

// A JSON value that must be a finite number in [lo, hi]; throws InputError(file, ...).
inline double checked_double(const nlohmann::json& value, const std::string& file, const std::string& key, double lo,
                             double hi) {
    const bool unbounded_above = hi >= std::numeric_limits<double>::max();
    const std::string rule = unbounded_above ? (lo > 0 && lo <= std::numeric_limits<double>::min()
                                                    ? std::string(", must be a positive number")
                                                    : ", must be a number >= " + checked_detail::show(lo))
                                             : ", must be a number in [" + checked_detail::show(lo) + ", " +
                                                   checked_detail::show(hi) + "]";
    if (!value.is_number()) throw InputError(file, "\"" + key + "\" is " + std::string(value.type_name()) + ", not a number" + rule);
    const double v = value.get<double>();
    if (!std::isfinite(v)) throw InputError(file, "\"" + key + "\" is NaN or infinite" + rule);
    if (v < lo || v > hi) throw InputError(file, "\"" + key + "\" is " + checked_detail::show(v) + rule);
    return v;
}

// A JSON value that must be a finite number (no bounds beyond that); throws InputError(file, ...).
inline double checked_finite(const nlohmann::json& value, const std::string& file, const std::string& key) {
    if (!value.is_number())
        throw InputError(file, "\"" + key + "\" is " + std::string(value.type_name()) + ", not a number");
    const double v = value.get<double>();
    if (!std::isfinite(v)) throw InputError(file, "\"" + key + "\" is NaN or infinite, must be a finite number");
    return v;
}

}  // namespace vh

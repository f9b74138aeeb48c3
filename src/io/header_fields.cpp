// Key-value header lines and typed field look-ups shared by the NRRD and MetaImage readers.
#include "io/header_fields.hpp"

namespace vh::io_detail {

std::optional<std::pair<std::string, std::string>> split_field_line(const std::string& line, char separator) {
    const std::size_t at = line.find(separator);
    if (at == std::string::npos) return std::nullopt;
    return std::make_pair(trim(line.substr(0, at)), trim(line.substr(at + 1)));
}

std::optional<std::string> HeaderFields::get(const std::string& key) const {
    const auto it = fields_.find(canonical_(key));
    if (it == fields_.end()) return std::nullopt;
    return it->second;
}

std::string HeaderFields::required(const std::string& key) const {
    auto v = get(key);
    if (!v) source_.fail("missing required field '" + key + "'");
    return *v;
}

std::int64_t HeaderFields::required_int(const std::string& key) const {
    const std::string text = required(key);
    const auto v = parse_int(text);
    if (!v) source_.fail("field '" + key + "' is not a number: '" + text + "'");
    return *v;
}

std::vector<std::int64_t> HeaderFields::positive_sizes(const std::string& key, std::int64_t count,
                                                       const std::string& count_label) const {
    const auto tokens = split_ws(required(key));
    if (static_cast<std::int64_t>(tokens.size()) != count)
        source_.fail("field '" + key + "' has " + std::to_string(tokens.size()) + " values, " + count_label);
    std::vector<std::int64_t> sizes;
    for (const auto& t : tokens) {
        const auto v = parse_int(t);
        if (!v) source_.fail("field '" + key + "' holds '" + t + "', not a whole number");
        if (*v <= 0) source_.fail("field '" + key + "' holds " + t + " (sizes must be positive)");
        sizes.push_back(*v);
    }
    return sizes;
}

std::optional<std::int64_t> HeaderFields::optional_int(const std::string& key, std::int64_t minimum) const {
    const auto text = get(key);
    if (!text) return std::nullopt;
    const auto v = parse_int(*text);
    if (!v || *v < minimum) {
        const char* rule = minimum < 0 ? "-1 or a non-negative number" : minimum == 0 ? "a non-negative number"
                                                                                       : "a positive number";
        source_.fail("field '" + key + "' must be " + rule + ", not '" + *text + "'");
    }
    return v;
}

std::optional<bool> HeaderFields::optional_bool(const std::string& key) const {
    const auto text = get(key);
    if (!text) return std::nullopt;
    const std::string v = lower(*text);
    if (v == "true" || v == "1" || v == "yes") return true;
    if (v == "false" || v == "0" || v == "no") return false;
    source_.fail("field '" + key + "' must be True or False, not '" + *text + "'");
}

}  // namespace vh::io_detail

// The fields of a text header (NRRD "field: value", MetaImage "Key = Value"): one parser of key-value lines and
// typed look-ups whose errors name the file and the field.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/reader_util.hpp"

namespace vh::io_detail {

// `line` split at the first `separator` into a trimmed key and value; nullopt when it has no separator.
std::optional<std::pair<std::string, std::string>> split_field_line(const std::string& line, char separator);

class HeaderFields {
public:
    // `canonical` maps a key to the one spelling fields are stored and looked up under (the format's rules: case,
    // aliases); messages name the key as the caller wrote it.
    using Canonical = std::string (*)(const std::string& key);
    HeaderFields(const Source& source, Canonical canonical) : source_(source), canonical_(canonical) {}

    // Stores a field; a later line with the same key wins.
    void set(const std::string& key, const std::string& value) { fields_[canonical_(key)] = value; }
    bool empty() const { return fields_.empty(); }

    std::optional<std::string> get(const std::string& key) const;
    // Fails with "missing required field 'KEY'".
    std::string required(const std::string& key) const;
    // A required whole number: "field 'KEY' is not a number: 'TEXT'".
    std::int64_t required_int(const std::string& key) const;
    // `count` positive whole numbers: "field 'KEY' has N values, COUNT_LABEL" / "holds 'T', not a whole number" /
    // "holds T (sizes must be positive)".
    std::vector<std::int64_t> positive_sizes(const std::string& key, std::int64_t count,
                                             const std::string& count_label) const;
    // An optional whole number >= `minimum` (-1, 0 or 1): "field 'KEY' must be -1 or a non-negative number / a
    // non-negative number / a positive number, not 'TEXT'".
    std::optional<std::int64_t> optional_int(const std::string& key, std::int64_t minimum) const;
    // An optional boolean (true/1/yes, false/0/no in any case): "field 'KEY' must be True or False, not 'TEXT'".
    std::optional<bool> optional_bool(const std::string& key) const;

    const Source& source() const { return source_; }

private:
    const Source& source_;
    Canonical canonical_;
    std::map<std::string, std::string> fields_;
};

}  // namespace vh::io_detail

// Reading a JSON document from a file with one-line errors that name the file.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace vh {

// Throws InputError(path, "cannot open <what>") or InputError(path, "is not valid JSON: ...").
nlohmann::json read_json_file(const std::string& path, const std::string& what);

}  // namespace vh

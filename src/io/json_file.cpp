// JSON files: open, parse, and report failures with the file's path.
#include "io/json_file.hpp"

#include <fstream>

#include "core/error.hpp"

namespace vh {

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open " + what);
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path, std::string("is not valid JSON: ") + e.what());
    }
}

}  // namespace vh

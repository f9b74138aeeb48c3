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
    } catch (const nlohmann::json::parse_error& e) {  // the library's own text is not for users
        throw InputError(path, "is not valid JSON (" + what + ": syntax error near byte " + std::to_string(e.byte) + ")");
    } catch (const nlohmann::json::exception&) {
        throw InputError(path, "is not valid JSON (" + what + ": a number overflows a double)");
    }
}

}  // namespace vh

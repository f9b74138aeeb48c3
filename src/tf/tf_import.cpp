// TF import dispatch: splits FILE#NAME, reads the file and picks the importer by content (see tf_import.hpp).
#include "tf/tf_import.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/checked_number.hpp"
#include "core/error.hpp"

namespace vh {

namespace tf_detail {

void TfSource::fail(const std::string& format, const std::string& problem) const {
    throw InputError(path, format.empty() ? problem : format + ": " + problem);
}

std::vector<double> whitespace_numbers(const TfSource& src, const std::string& format, const std::string& text,
                                       const std::string& what) {
    std::istringstream in(text);
    std::vector<double> out;
    std::string word;
    while (in >> word) {
        char* end = nullptr;
        const double v = std::strtod(word.c_str(), &end);
        if (end == word.c_str() || *end != '\0') src.fail(format, what + " holds '" + word + "', not a number");
        out.push_back(v);
    }
    return out;
}

std::vector<double> counted_numbers(const TfSource& src, const std::string& format, const std::string& text,
                                    std::size_t group, const std::string& what) {
    auto v = whitespace_numbers(src, format, text, what);
    if (v.empty()) src.fail(format, what + " is empty");
    // The count is compared as a double first: a negative, fractional or huge count is refused, never cast.
    const double count = v[0];
    const bool whole_count = count >= 0 && count + 1 == static_cast<double>(v.size());
    const std::size_t n = whole_count ? checked_integer<std::size_t>(count, src.path, what + " count", 0, v.size() - 1) : 0;
    if (!whole_count || n % group != 0)
        src.fail(format, what + " must be a count N followed by N values in groups of " + std::to_string(group) +
                             " (it holds " + std::to_string(v.size() - 1) + " values, count " + std::to_string(count) + ")");
    v.erase(v.begin());
    return v;
}

}  // namespace tf_detail

namespace {

using tf_detail::TfSource;

bool ends_with(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    for (std::size_t i = 0; i < suffix.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
    return true;
}

std::size_t first_non_space(const std::string& text) {
    std::size_t i = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // UTF-8 byte order mark
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    return i;
}

}  // namespace

ImportedTf import_transfer_function(const std::string& spec) {
    TfSource src;
    src.path = spec;
    std::error_code ec;
    const std::size_t hash = spec.rfind('#');
    if (hash != std::string::npos && !std::filesystem::exists(spec, ec)) {
        src.path = spec.substr(0, hash);
        src.preset = spec.substr(hash + 1);
    }
    if (std::filesystem::is_directory(src.path, ec)) src.fail("", "is a directory, not a transfer function file");
    std::ifstream in(src.path, std::ios::binary);
    if (!in) src.fail("", "cannot open transfer function file: no such file or not readable");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    ImportedTf out = import_transfer_function_text(buffer.str(), src.path, src.preset);
    out.tf.source = spec;
    return out;
}

ImportedTf import_transfer_function_text(std::string text, const std::string& name, const std::string& preset) {
    TfSource src;
    src.path = name;
    src.preset = preset;
    src.text = std::move(text);
    if (src.text.size() > (std::size_t{64} << 20)) src.fail("", "transfer function file is larger than 64 MiB");

    ImportedTf out;
    const std::size_t start = first_non_space(src.text);
    if (ends_with(src.path, ".2dt"))
        src.fail("ImageVis3D 2D transfer function (.2dt)",
                 "2D transfer functions (value x gradient magnitude) are not supported; vishist's TFs are 1D "
                 "(export a 1D TF, .1dt, instead)");
    if (start >= src.text.size()) src.fail("", "is empty (not a transfer function)");
    const char first = src.text[start];
    if (first == '{' || first == '[') {
        try {
            out = tf_detail::import_json_tf(src);
        } catch (const nlohmann::json::exception&) {  // a value of an unexpected JSON type deep in a preset
            src.fail("JSON", "a value has an unexpected type (a string or object where a number or list belongs)");
        }
    }
    else if (first == '<') out = tf_detail::import_xml_tf(src);
    else if (ends_with(src.path, ".vp")) out = tf_detail::import_slicer_vp(src);
    else if (ends_with(src.path, ".1dt")) out = tf_detail::import_imagevis_1dt(src);
    else {
        // Text without a telling extension: a .1dt holds one count and 4 numbers per entry; a .vp has 9 lines.
        std::istringstream lines(src.text);
        std::string line;
        int count = 0;
        while (std::getline(lines, line)) ++count;
        if (count >= 9) out = tf_detail::import_slicer_vp(src);
        else if (count >= 2) out = tf_detail::import_imagevis_1dt(src);
        else
            src.fail("", "unknown transfer function format (supported: vishist JSON, ParaView/VolView presets, "
                         "Slicer presets.xml/.vp/.vp.json, Inviwo .itf, Voreen .tfi, ImageVis3D .1dt)");
    }
    if (!src.preset.empty() && out.format.find(src.preset) == std::string::npos)
        src.fail(out.format, "holds a single transfer function; '#" + src.preset + "' names no preset in it");
    out.tf.source = src.preset.empty() ? src.path : src.path + "#" + src.preset;
    try {
        validate(out.tf, src.path);
    } catch (const InputError& e) {
        // validate names the path; add the format.
        const std::string msg = e.what();
        throw InputError(src.path, out.format + ": " + msg.substr(std::min(msg.size(), src.path.size() + 2)));
    }
    return out;
}

}  // namespace vh

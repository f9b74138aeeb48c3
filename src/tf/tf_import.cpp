// The table of TF import formats and the dispatch: splits FILE#NAME, reads the file and picks the importer.
#include "tf/tf_import.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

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

std::size_t line_count(std::string_view text) {
    std::size_t lines = 0, start = 0;
    while (start < text.size()) {
        const std::size_t end = text.find('\n', start);
        ++lines;
        if (end == std::string_view::npos) break;
        start = end + 1;
    }
    return lines;
}

ImportedTf read_json_family(const TfSource& src) {
    try {
        return tf_detail::import_json_tf(src);
    } catch (const nlohmann::json::exception&) {  // a value of an unexpected JSON type deep in a preset
        src.fail("JSON", "a value has an unexpected type (a string or object where a number or list belongs)");
    }
}

ImportedTf refuse_2d(const TfSource& src) {
    src.fail("ImageVis3D 2D transfer function (.2dt)",
             "2D transfer functions (value x gradient magnitude) are not supported; vishist's TFs are 1D "
             "(export a 1D TF, .1dt, instead)");
}

}  // namespace

const std::vector<TfImportFormat>& tf_import_formats() {
    static const std::vector<TfImportFormat> formats = {
        {"vishist JSON, ParaView/VolView presets, Slicer .vp.json", {}, read_json_family,
         [](std::string_view text) { return text.front() == '{' || text.front() == '['; }, nullptr},
        {"Slicer presets.xml, Inviwo .itf, Voreen .tfi", {}, tf_detail::import_xml_tf,
         [](std::string_view text) { return text.front() == '<'; }, nullptr},
        // Text without a telling suffix: a .vp has 9 lines; a .1dt holds one count and 4 numbers per entry.
        {"Slicer .vp", {".vp"}, tf_detail::import_slicer_vp, nullptr,
         [](std::string_view text) { return line_count(text) >= 9; }},
        {"ImageVis3D .1dt", {".1dt"}, tf_detail::import_imagevis_1dt, nullptr,
         [](std::string_view text) { return line_count(text) >= 2; }},
        {"ImageVis3D .2dt", {".2dt"}, refuse_2d, nullptr, nullptr, true},
    };
    return formats;
}

std::string supported_tf_formats() {
    std::string out;
    for (const TfImportFormat& f : tf_import_formats())
        if (!f.refused) out += (out.empty() ? "" : ", ") + std::string(f.name);
    return out;
}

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

    // A suffix that names a refused format wins; then what the content says, then the suffix, then a guess.
    const TfImportFormat* chosen = nullptr;
    for (const TfImportFormat& f : tf_import_formats())
        for (const std::string& suffix : f.suffixes)
            if (f.refused && ends_with(src.path, suffix)) chosen = &f;
    const std::size_t start = first_non_space(src.text);
    if (!chosen && start >= src.text.size()) src.fail("", "is empty (not a transfer function)");
    const std::string_view content = std::string_view(src.text).substr(std::min(start, src.text.size()));
    for (const TfImportFormat& f : tf_import_formats())
        if (!chosen && f.told_by_content && f.told_by_content(content)) chosen = &f;
    for (const TfImportFormat& f : tf_import_formats())
        for (const std::string& suffix : f.suffixes)
            if (!chosen && ends_with(src.path, suffix)) chosen = &f;
    for (const TfImportFormat& f : tf_import_formats())
        if (!chosen && f.guessed_from && f.guessed_from(src.text)) chosen = &f;
    if (!chosen) src.fail("", "unknown transfer function format (supported: " + supported_tf_formats() + ")");
    ImportedTf out = chosen->read(src);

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

// Line-based transfer functions: 3D Slicer .vp (volume property) and ImageVis3D .1dt (see tf_import.hpp).
#include <cmath>
#include <sstream>

#include "core/checked_number.hpp"
#include "core/error.hpp"
#include "tf/tf_import.hpp"

namespace vh::tf_detail {

namespace {

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        out.push_back(line);
    }
    while (!out.empty() && out.back().find_first_not_of(" \t") == std::string::npos) out.pop_back();
    return out;
}

}  // namespace

ImportedTf import_slicer_vp(const TfSource& src) {
    const std::string format = "Slicer volume property (.vp)";
    const auto lines = lines_of(src.text);
    // interpolation, shade, ambient, diffuse, specular, specular power, scalar opacity, gradient opacity, colour.
    if (lines.size() < 9)
        src.fail(format, "has " + std::to_string(lines.size()) + " lines; a .vp file has 9 (interpolation, shade, "
                         "ambient, diffuse, specular, specular power, scalar opacity, gradient opacity, colour)");
    for (int i = 0; i < 6; ++i)
        if (whitespace_numbers(src, format, lines[i], "line " + std::to_string(i + 1)).size() != 1)
            src.fail(format, "line " + std::to_string(i + 1) + " must hold one number");
    ImportedTf out;
    const auto o = counted_numbers(src, format, lines[6], 2, "line 7 (scalar opacity)");
    for (std::size_t i = 0; i < o.size(); i += 2) out.tf.opacity.push_back({o[i], o[i + 1]});
    const auto g = counted_numbers(src, format, lines[7], 2, "line 8 (gradient opacity)");
    const auto c = counted_numbers(src, format, lines[8], 4, "line 9 (colour transfer)");
    for (std::size_t i = 0; i < c.size(); i += 4) out.tf.color.push_back({c[i], {c[i + 1], c[i + 2], c[i + 3]}});
    bool constant_one = true;
    for (std::size_t i = 1; i < g.size(); i += 2)
        if (g[i] != 1.0) constant_one = false;
    if (!constant_one) out.warnings.push_back("the gradient opacity is ignored (vishist's TFs are 1D)");
    out.tf.data_space = true;
    out.format = format;
    return out;
}

ImportedTf import_imagevis_1dt(const TfSource& src) {
    const std::string format = "ImageVis3D 1D transfer function (.1dt)";
    const auto v = whitespace_numbers(src, format, src.text, "the file");
    if (v.empty()) src.fail(format, "is empty");
    // The count is checked before it is cast (a negative or huge count is refused, not wrapped).
    constexpr std::size_t kMaxEntries = 1 << 30;
    const double count = v[0];
    if (!(count >= 2 && count <= static_cast<double>(kMaxEntries)) || count != std::floor(count))
        src.fail(format, "the first number must be the entry count (2 to " + std::to_string(kMaxEntries) + "), not " +
                             std::to_string(count));
    const auto n = checked_integer<std::size_t>(count, src.path, "entry count", 2, kMaxEntries);
    if (v.size() != 1 + 4 * n)
        src.fail(format, "holds " + std::to_string(v.size() - 1) + " values after the count " + std::to_string(n) +
                             ", expected " + std::to_string(4 * n) + " (r g b a per entry)");
    ImportedTf out;
    // Entry i sits at x = i / (N - 1) of the value range (for 8-bit data with 256 entries: entry v at value v).
    for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i) / static_cast<double>(n - 1);
        out.tf.color.push_back({x, {v[1 + 4 * i], v[2 + 4 * i], v[3 + 4 * i]}});
        out.tf.opacity.push_back({x, v[4 + 4 * i]});
    }
    out.format = format;
    return out;
}

}  // namespace vh::tf_detail

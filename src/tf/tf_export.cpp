// Transfer-function export (see tf_export.hpp). Each target gets the TF's own control points; targets that hold
// RGBA points (Inviwo, Voreen) get the union of the opacity and colour positions, colours and opacities
// interpolated there, so the opacity table is unchanged.
#include "tf/tf_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "core/error.hpp"

namespace vh {

namespace {

std::string num(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

double alpha_at(const std::vector<OpacityPoint>& p, double x) {
    if (x <= p.front().x) return p.front().alpha;
    if (x >= p.back().x) return p.back().alpha;
    for (std::size_t k = 1; k < p.size(); ++k)
        if (x < p[k].x || (x == p[k].x && (k + 1 == p.size() || p[k + 1].x != x)))
            return p[k].x == p[k - 1].x ? p[k].alpha
                                        : p[k - 1].alpha + (x - p[k - 1].x) / (p[k].x - p[k - 1].x) * (p[k].alpha - p[k - 1].alpha);
    return p.back().alpha;
}

std::array<double, 3> color_at(const TransferFunction& tf, double x) {
    if (tf.color.empty()) return {1.0, 1.0, 1.0};
    const auto& p = tf.color;
    if (x <= p.front().x) return p.front().rgb;
    if (x >= p.back().x) return p.back().rgb;
    for (std::size_t k = 1; k < p.size(); ++k)
        if (x <= p[k].x) {
            if (p[k].x == p[k - 1].x) return p[k].rgb;
            const double w = (x - p[k - 1].x) / (p[k].x - p[k - 1].x);
            return {p[k - 1].rgb[0] + w * (p[k].rgb[0] - p[k - 1].rgb[0]), p[k - 1].rgb[1] + w * (p[k].rgb[1] - p[k - 1].rgb[1]),
                    p[k - 1].rgb[2] + w * (p[k].rgb[2] - p[k - 1].rgb[2])};
        }
    return p.back().rgb;
}

// The TF in the space the target wants: normalised [0,1] or data values.
TransferFunction in_space(const TransferFunction& tf, bool data_space, const std::optional<std::pair<double, double>>& range,
                          const std::string& format) {
    if (tf.data_space == data_space) return tf;
    if (!range)
        throw UsageError(std::string("exporting ") + (tf.data_space ? "a data-space" : "a normalised") + " TF to " +
                         format + " needs --range LO HI (the value range its x " +
                         (tf.data_space ? "is normalised over" : "maps to") + ")");
    const double lo = range->first, hi = range->second;  // not a structured binding: clang 14 cannot capture one
    if (!(hi > lo)) throw UsageError("--range needs LO < HI");
    TransferFunction out = tf;
    out.data_space = data_space;
    const auto map = [&](double x) { return data_space ? lo + x * (hi - lo) : (x - lo) / (hi - lo); };
    for (auto& p : out.opacity) p.x = map(p.x);
    for (auto& p : out.color) p.x = map(p.x);
    return out;
}

// Opacity points extended to cover [0, 1] (ParaView rescales a preset's own x range to the data range).
std::vector<OpacityPoint> spanning_unit(const std::vector<OpacityPoint>& pts) {
    std::vector<OpacityPoint> out = pts;
    if (out.front().x > 0.0) out.insert(out.begin(), {0.0, out.front().alpha});
    if (out.back().x < 1.0) out.push_back({1.0, out.back().alpha});
    return out;
}
std::vector<ColorPoint> spanning_unit(const std::vector<ColorPoint>& pts) {
    std::vector<ColorPoint> out = pts.empty() ? std::vector<ColorPoint>{{0.0, {1, 1, 1}}, {1.0, {1, 1, 1}}} : pts;
    if (out.front().x > 0.0) out.insert(out.begin(), {0.0, out.front().rgb});
    if (out.back().x < 1.0) out.push_back({1.0, out.back().rgb});
    return out;
}

struct Rgba {
    double x;
    double alpha;
    std::array<double, 3> rgb;
};
// Opacity points (steps kept) plus colour positions, with the other channel interpolated.
std::vector<Rgba> rgba_points(const TransferFunction& tf) {
    std::vector<Rgba> out;
    for (const auto& p : tf.opacity) out.push_back({p.x, p.alpha, color_at(tf, p.x)});
    for (const auto& c : tf.color) {
        const bool present = std::any_of(tf.opacity.begin(), tf.opacity.end(), [&](const auto& p) { return p.x == c.x; });
        if (!present) out.push_back({c.x, alpha_at(tf.opacity, c.x), c.rgb});
    }
    std::stable_sort(out.begin(), out.end(), [](const Rgba& a, const Rgba& b) { return a.x < b.x; });
    return out;
}

std::string xml_text(const pugi::xml_document& doc) {
    std::ostringstream out;
    doc.save(out, "    ");
    return out.str();
}

std::string to_vishist(const TransferFunction& tf) {
    nlohmann::json doc;
    doc["space"] = tf.data_space ? "data" : "normalized";
    doc["opacity"] = nlohmann::json::array();
    for (const auto& p : tf.opacity) doc["opacity"].push_back({p.x, p.alpha});
    if (tf.opacity_unit_distance > 0.0) doc["opacity_unit_distance"] = tf.opacity_unit_distance;
    if (!tf.color.empty()) {
        doc["color"] = nlohmann::json::array();
        for (const auto& p : tf.color) doc["color"].push_back({p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
    }
    return doc.dump(1) + "\n";
}

std::string to_paraview(const TransferFunction& tf, const std::string& name) {
    nlohmann::json preset;
    preset["Name"] = name;
    preset["ColorSpace"] = "RGB";
    nlohmann::json points = nlohmann::json::array(), rgb = nlohmann::json::array();
    const auto opacity = tf.data_space ? tf.opacity : spanning_unit(tf.opacity);
    const auto color = tf.data_space ? (tf.color.empty() ? std::vector<ColorPoint>{{opacity.front().x, {1, 1, 1}}, {opacity.back().x, {1, 1, 1}}} : tf.color)
                                     : spanning_unit(tf.color);
    for (const auto& p : opacity) points.insert(points.end(), {p.x, p.alpha, 0.5, 0.0});
    for (const auto& p : color) rgb.insert(rgb.end(), {p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
    preset["Points"] = points;
    preset["RGBPoints"] = rgb;
    if (tf.data_space) preset["AbsoluteRange"] = true;
    return nlohmann::json::array({preset}).dump(1) + "\n";
}

std::string to_slicer_vp(const TransferFunction& tf) {
    std::string out = "1\n0\n0.1\n0.9\n0.2\n10\n";  // linear interpolation, no shading, Slicer's default lighting
    out += std::to_string(2 * tf.opacity.size());
    for (const auto& p : tf.opacity) out += " " + num(p.x) + " " + num(p.alpha);
    out += "\n4 0 1 255 1\n";  // gradient opacity: constant 1 (none)
    const auto color = tf.color.empty() ? std::vector<ColorPoint>{{tf.opacity.front().x, {1, 1, 1}}, {tf.opacity.back().x, {1, 1, 1}}} : tf.color;
    out += std::to_string(4 * color.size());
    for (const auto& p : color) out += " " + num(p.x) + " " + num(p.rgb[0]) + " " + num(p.rgb[1]) + " " + num(p.rgb[2]);
    return out + "\n";
}

std::string to_inviwo(const TransferFunction& tf) {
    pugi::xml_document doc;
    auto decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    auto root = doc.append_child("InviwoTreeData");
    root.append_attribute("version") = "1.0";
    root.append_child("maskMin").append_attribute("content") = "0";
    root.append_child("maskMax").append_attribute("content") = "1";
    auto points = root.append_child("dataPoints");
    for (const auto& p : rgba_points(tf)) {
        auto point = points.append_child("point");
        auto pos = point.append_child("pos");
        pos.append_attribute("x") = num(p.x).c_str();
        pos.append_attribute("y") = num(p.alpha).c_str();
        auto rgba = point.append_child("rgba");
        rgba.append_attribute("x") = num(p.rgb[0]).c_str();
        rgba.append_attribute("y") = num(p.rgb[1]).c_str();
        rgba.append_attribute("z") = num(p.rgb[2]).c_str();
        rgba.append_attribute("w") = num(p.alpha).c_str();
    }
    return xml_text(doc);
}

std::string to_voreen(const TransferFunction& tf) {
    pugi::xml_document doc;
    auto decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    auto root = doc.append_child("VoreenData");
    root.append_attribute("version") = "1";
    auto tfi = root.append_child("TransFuncIntensity");
    tfi.append_attribute("type") = "TransFuncIntensity";
    auto keys = tfi.append_child("Keys");
    const auto byte = [](double c) { return static_cast<int>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); };
    const auto put_color = [&](pugi::xml_node key, const char* name, const Rgba& p) {
        auto c = key.append_child(name);
        c.append_attribute("r") = byte(p.rgb[0]);
        c.append_attribute("g") = byte(p.rgb[1]);
        c.append_attribute("b") = byte(p.rgb[2]);
        c.append_attribute("a") = byte(p.alpha);
    };
    const auto pts = rgba_points(tf);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        auto key = keys.append_child("key");
        key.append_attribute("type") = "TransFuncMappingKey";
        key.append_child("intensity").append_attribute("value") = num(pts[i].x).c_str();
        const bool split = i + 1 < pts.size() && pts[i + 1].x == pts[i].x;
        key.append_child("split").append_attribute("value") = split ? "true" : "false";
        put_color(key, "colorL", pts[i]);
        if (split) put_color(key, "colorR", pts[++i]);
    }
    return xml_text(doc);
}

}  // namespace

const std::vector<TfExportFormat>& tf_export_formats() {
    static const std::vector<TfExportFormat> formats = {
        {"vishist", "vishist JSON TF (docs/formats.md)", false},
        {"paraview", "ParaView colour-map preset (.json; Import Presets)", false},
        {"slicer", "3D Slicer volume property (.vp; data values, needs --range for a normalised TF)", true},
        {"itf", "Inviwo transfer function (.itf)", false},
        {"tfi", "Voreen intensity transfer function (.tfi; colours and opacities stored as 0..255)", false},
    };
    return formats;
}

std::string export_transfer_function(const TransferFunction& tf, const std::string& format,
                                     const std::optional<std::pair<double, double>>& range, const std::string& name) {
    validate(tf, tf.source.empty() ? "transfer function" : tf.source);
    if (format == "vishist") return to_vishist(tf);
    if (format == "paraview") return to_paraview(tf.data_space && range ? in_space(tf, false, range, format) : tf, name);
    if (format == "slicer") return to_slicer_vp(in_space(tf, true, range, "Slicer .vp"));
    if (format == "itf") return to_inviwo(in_space(tf, false, range, "Inviwo .itf"));
    if (format == "tfi") return to_voreen(in_space(tf, false, range, "Voreen .tfi"));
    std::string names;
    for (const auto& f : tf_export_formats()) names += (names.empty() ? "" : ", ") + std::string(f.name);
    throw UsageError("unknown TF export format '" + format + "' (supported: " + names + ")");
}

}  // namespace vh

// JSON transfer functions: vishist's own, ParaView presets (Points with midpoint/sharpness, RGBPoints, colour-only),
// VolView presets (OpacityPoints, AbsoluteRange) and Slicer .vp.json (see tf_import.hpp).
#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "tf/tf_import.hpp"

namespace vh::tf_detail {

namespace {

using nlohmann::json;

// Drops commas that are followed (after white space) by ']' or '}', outside strings: ParaView's JSON reader
// (jsoncpp) accepts them and its bundled ColorMaps.json has them.
std::string without_trailing_commas(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    bool in_string = false, escaped = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            out.push_back(c);
            if (escaped) escaped = false;
            else if (c == '\\') escaped = true;
            else if (c == '"') in_string = false;
            continue;
        }
        if (c == '"') in_string = true;
        if (c == ',') {
            std::size_t j = i + 1;
            while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
            if (j < text.size() && (text[j] == ']' || text[j] == '}')) {
                out.push_back(' ');  // keep byte offsets for messages
                continue;
            }
        }
        out.push_back(c);
    }
    return out;
}

struct Reader {
    const TfSource& src;
    std::string format;

    [[noreturn]] void fail(const std::string& problem) const { src.fail(format, problem); }
    double number(const json& v, const std::string& where) const {
        // The wording of checked_finite (core/checked_number.hpp): the key, the kind of value found.
        if (!v.is_number()) fail("\"" + where + "\" is " + std::string(v.type_name()) + ", not a number");
        const double x = v.get<double>();
        if (!std::isfinite(x)) fail("\"" + where + "\" is NaN or infinite, must be a finite number");
        return x;
    }
    const json& member(const json& obj, const char* key, const std::string& where) const {
        if (!obj.is_object() || !obj.contains(key)) fail(where + " has no \"" + key + "\"");
        return obj.at(key);
    }
    std::vector<double> numbers(const json& arr, std::size_t group, const std::string& what,
                                const std::string& groups) const {
        if (!arr.is_array()) fail("\"" + what + "\" is not a list of numbers");
        if (arr.size() % group != 0 || arr.empty())
            fail("\"" + what + "\" must hold " + groups + " (it holds " + std::to_string(arr.size()) + " numbers)");
        std::vector<double> out;
        for (std::size_t i = 0; i < arr.size(); ++i) out.push_back(number(arr[i], what + "[" + std::to_string(i) + "]"));
        return out;
    }
};

void normalise_x(std::vector<OpacityPoint>& pts) {
    if (pts.empty()) return;
    double lo = pts.front().x, hi = pts.front().x;
    for (const auto& p : pts) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    for (auto& p : pts) p.x = hi > lo ? (p.x - lo) / (hi - lo) : 0.0;
}
void normalise_x(std::vector<ColorPoint>& pts) {
    if (pts.empty()) return;
    double lo = pts.front().x, hi = pts.front().x;
    for (const auto& p : pts) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
    for (auto& p : pts) p.x = hi > lo ? (p.x - lo) / (hi - lo) : 0.0;
}

// ParaView preset object (also VolView's, which writes OpacityPoints as x, alpha pairs).
ImportedTf from_paraview(const Reader& r, const json& preset, const std::string& kind) {
    ImportedTf out;
    const bool absolute = preset.contains("AbsoluteRange") && preset.at("AbsoluteRange").is_boolean() &&
                          preset.at("AbsoluteRange").get<bool>();
    if (preset.contains("Points")) {
        const auto v = r.numbers(preset.at("Points"), 4, "Points", "x, alpha, midpoint, sharpness quadruples");
        std::vector<std::array<double, 4>> nodes;
        for (std::size_t i = 0; i < v.size(); i += 4) nodes.push_back({v[i], v[i + 1], v[i + 2], v[i + 3]});
        std::stable_sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
        add_vtk_opacity_nodes(out.tf, nodes);
    } else if (preset.contains("OpacityPoints")) {
        const auto v = r.numbers(preset.at("OpacityPoints"), 2, "OpacityPoints", "x, alpha pairs");
        for (std::size_t i = 0; i < v.size(); i += 2) out.tf.opacity.push_back({v[i], v[i + 1]});
        std::stable_sort(out.tf.opacity.begin(), out.tf.opacity.end(), [](auto& a, auto& b) { return a.x < b.x; });
    }
    if (preset.contains("RGBPoints")) {
        const auto v = r.numbers(preset.at("RGBPoints"), 4, "RGBPoints", "x, r, g, b quadruples");
        for (std::size_t i = 0; i < v.size(); i += 4) out.tf.color.push_back({v[i], {v[i + 1], v[i + 2], v[i + 3]}});
        std::stable_sort(out.tf.color.begin(), out.tf.color.end(), [](auto& a, auto& b) { return a.x < b.x; });
    }
    if (out.tf.opacity.empty() && out.tf.color.empty())
        r.fail("the preset has no \"Points\", \"OpacityPoints\" or \"RGBPoints\"");
    for (const auto& p : out.tf.opacity)
        if (!std::isfinite(p.x)) r.fail("an opacity point's x is NaN or infinite");
    for (const auto& p : out.tf.color)
        if (!std::isfinite(p.x)) r.fail("a colour point's x is NaN or infinite");
    if (absolute) {
        out.tf.data_space = true;  // AbsoluteRange: the points are data values, not rescaled
    } else {
        // ParaView rescales a preset to the data range when it is applied: each function's own x range maps to it.
        normalise_x(out.tf.opacity);
        normalise_x(out.tf.color);
    }
    if (out.tf.opacity.empty()) {
        out.tf.opacity = {{0.0, 0.0}, {1.0, 1.0}};
        if (absolute) {
            const double lo = out.tf.color.front().x, hi = out.tf.color.back().x;
            out.tf.opacity = {{lo, 0.0}, {hi, 1.0}};
        }
        out.warnings.push_back("the preset has colours only (no opacity \"Points\"); opacity is the default ramp "
                               "from 0 to 1 over the range");
    }
    out.format = kind;
    return out;
}

ImportedTf from_slicer_json(const Reader& r, const json& doc) {
    const json& props = r.member(doc, "volumeProperties", "the file");
    if (!props.is_array() || props.empty()) r.fail("\"volumeProperties\" is empty");
    if (props.size() > 1 && r.src.preset.empty()) r.fail("holds several volume properties; only one is supported");
    const json& comps = r.member(props[0], "components", "volumeProperties[0]");
    if (!comps.is_array() || comps.empty()) r.fail("\"components\" is empty");
    ImportedTf out;
    if (comps.size() > 1)
        out.warnings.push_back("the volume property has " + std::to_string(comps.size()) +
                               " components; the first one is used");
    const json& c = comps[0];
    const json& opacity = r.member(r.member(c, "scalarOpacity", "components[0]"), "points", "scalarOpacity");
    if (!opacity.is_array() || opacity.empty()) r.fail("\"scalarOpacity\" has no points");
    std::vector<std::array<double, 4>> nodes;
    for (std::size_t i = 0; i < opacity.size(); ++i) {
        const std::string w = "scalarOpacity point " + std::to_string(i);
        const json& p = opacity[i];
        nodes.push_back({r.number(r.member(p, "x", w), w + " x"), r.number(r.member(p, "y", w), w + " y"),
                         p.contains("midpoint") ? r.number(p.at("midpoint"), w + " midpoint") : 0.5,
                         p.contains("sharpness") ? r.number(p.at("sharpness"), w + " sharpness") : 0.0});
    }
    std::stable_sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a[0] < b[0]; });
    add_vtk_opacity_nodes(out.tf, nodes);
    if (c.contains("rgbTransferFunction") && c.at("rgbTransferFunction").contains("points")) {
        const json& pts = c.at("rgbTransferFunction").at("points");
        for (std::size_t i = 0; pts.is_array() && i < pts.size(); ++i) {
            const std::string w = "rgbTransferFunction point " + std::to_string(i);
            const json& col = r.member(pts[i], "color", w);
            if (!col.is_array() || col.size() != 3) r.fail(w + " \"color\" is not [r, g, b]");
            out.tf.color.push_back({r.number(r.member(pts[i], "x", w), w + " x"),
                                    {r.number(col[0], w), r.number(col[1], w), r.number(col[2], w)}});
        }
        std::stable_sort(out.tf.color.begin(), out.tf.color.end(), [](auto& a, auto& b) { return a.x < b.x; });
    }
    out.tf.data_space = true;  // Slicer's points are data values
    const bool gradient_off = c.contains("disableGradientOpacity") && c.at("disableGradientOpacity").is_boolean() &&
                              c.at("disableGradientOpacity").get<bool>();
    if (!gradient_off && c.contains("gradientOpacity") && c.at("gradientOpacity").contains("points")) {
        const json& g = c.at("gradientOpacity").at("points");
        bool constant_one = true;
        for (const auto& p : g)
            if (!p.contains("y") || !p.at("y").is_number() || p.at("y").get<double>() != 1.0) constant_one = false;
        if (!constant_one) out.warnings.push_back("the gradient opacity is ignored (vishist's TFs are 1D)");
    }
    if (c.contains("scalarOpacityUnitDistance")) {
        // VTK's opacities hold per d world units; ours per the volume's smallest spacing: sample_table converts.
        const double d = r.number(c.at("scalarOpacityUnitDistance"), "scalarOpacityUnitDistance");
        if (!(d > 0.0) || !std::isfinite(d)) r.fail("\"scalarOpacityUnitDistance\" must be a positive number");
        out.tf.opacity_unit_distance = d;
        out.warnings.push_back("scalarOpacityUnitDistance " + c.at("scalarOpacityUnitDistance").dump() +
                               " is applied: opacities become 1-(1-a)^(s/d) per smallest voxel spacing s "
                               "(docs/formats.md)");
    }
    out.format = "Slicer volume property (.vp.json)";
    return out;
}

ImportedTf from_ours(const Reader& r, const json& doc) {
    ImportedTf out;
    TransferFunction& tf = out.tf;
    if (doc.contains("space")) {
        const std::string space = doc.at("space").is_string() ? doc.at("space").get<std::string>() : "";
        if (space == "data") tf.data_space = true;
        else if (space != "normalized" && space != "normalised") r.fail("\"space\" must be \"data\" or \"normalized\"");
    }
    const json& opacity = doc.at("opacity");
    if (!opacity.is_array() || opacity.empty()) r.fail("\"opacity\" must be a non-empty list of [x, alpha]");
    for (std::size_t i = 0; i < opacity.size(); ++i) {
        const json& p = opacity[i];
        if (!p.is_array() || p.size() != 2) r.fail("opacity point " + std::to_string(i) + " is not [x, alpha]");
        tf.opacity.push_back({r.number(p[0], "opacity point " + std::to_string(i) + " x"),
                              r.number(p[1], "opacity point " + std::to_string(i) + " alpha")});
    }
    if (doc.contains("color")) {
        const json& color = doc.at("color");
        if (!color.is_array()) r.fail("\"color\" must be a list of [x, r, g, b]");
        for (std::size_t i = 0; i < color.size(); ++i) {
            const json& p = color[i];
            const std::string w = "color point " + std::to_string(i);
            if (!p.is_array() || p.size() != 4) r.fail(w + " is not [x, r, g, b]");
            tf.color.push_back({r.number(p[0], w), {r.number(p[1], w), r.number(p[2], w), r.number(p[3], w)}});
        }
    }
    if (doc.contains("opacity_unit_distance")) {
        tf.opacity_unit_distance = r.number(doc.at("opacity_unit_distance"), "opacity_unit_distance");
        if (!(tf.opacity_unit_distance > 0.0)) r.fail("\"opacity_unit_distance\" must be a positive number");
    }
    out.format = "vishist TF";
    return out;
}

}  // namespace

ImportedTf import_json_tf(const TfSource& src) {
    json doc;
    try {
        doc = json::parse(without_trailing_commas(src.text));
    } catch (const json::parse_error& e) {
        src.fail("JSON", "is not valid JSON (syntax error near byte " + std::to_string(e.byte) + ")");
    } catch (const json::exception&) {
        src.fail("JSON", "is not valid JSON (a number overflows a double)");
    }
    Reader r{src, "JSON"};
    // A list of presets (ParaView, VolView) or one object.
    if (doc.is_array()) {
        if (doc.empty()) r.fail("is an empty list of presets");
        std::vector<std::string> names;
        const json* chosen = nullptr;
        for (const auto& p : doc) {
            if (!p.is_object()) r.fail("is a list whose entries are not preset objects");
            const std::string name = p.contains("Name") && p.at("Name").is_string() ? p.at("Name").get<std::string>() : "";
            names.push_back(name);
            if (!src.preset.empty() && name == src.preset && !chosen) chosen = &p;
        }
        const bool volview = doc.front().contains("OpacityPoints");
        r.format = volview ? "VolView preset list" : "ParaView preset list";
        if (!src.preset.empty() && !chosen) {
            std::string list;
            for (std::size_t i = 0; i < names.size() && i < 40; ++i) list += (i ? ", " : "") + ("'" + names[i] + "'");
            if (names.size() > 40) list += ", ...";
            r.fail("no preset named '" + src.preset + "' (" + std::to_string(names.size()) + " presets: " + list + ")");
        }
        ImportedTf out;
        if (!chosen) chosen = &doc.front();
        r.format = (volview ? "VolView preset '" : "ParaView preset '") +
                   (chosen->contains("Name") && chosen->at("Name").is_string() ? chosen->at("Name").get<std::string>() : "") + "'";
        out = from_paraview(r, *chosen, r.format);
        if (src.preset.empty() && doc.size() > 1)
            out.warnings.push_back("the file holds " + std::to_string(doc.size()) + " presets; read the first, " +
                                   r.format + " (choose one with FILE#NAME)");
        return out;
    }
    if (!doc.is_object()) r.fail("is neither a TF object nor a list of presets");
    if (doc.contains("volumeProperties")) {
        r.format = "Slicer volume property (.vp.json)";
        return from_slicer_json(r, doc);
    }
    if (doc.contains("opacity")) {
        r.format = "vishist TF";
        return from_ours(r, doc);
    }
    if (doc.contains("Points") || doc.contains("RGBPoints") || doc.contains("OpacityPoints")) {
        const std::string name = doc.contains("Name") && doc.at("Name").is_string() ? doc.at("Name").get<std::string>() : "";
        r.format = std::string(doc.contains("OpacityPoints") ? "VolView" : "ParaView") + " preset '" + name + "'";
        return from_paraview(r, doc, r.format);
    }
    r.fail("is neither a vishist TF ({\"opacity\": [[x, alpha], ...]}), a ParaView/VolView preset (\"Points\", "
           "\"RGBPoints\", \"OpacityPoints\") nor a Slicer .vp.json (\"volumeProperties\")");
}

}  // namespace vh::tf_detail

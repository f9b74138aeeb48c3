// Reading, validating and sampling transfer functions (our JSON and ParaView presets).
#include "tf/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "io/json_file.hpp"
#include "core/atomic_file.hpp"

namespace vh {

namespace {

using nlohmann::json;

double number(const json& value, const std::string& path, const std::string& where) {
    if (!value.is_number()) throw InputError(path, where + " is not a number");
    return value.get<double>();
}

// ParaView presets are rescaled to the data range when applied; we do the same by normalising their x range.
TransferFunction from_paraview(const json& preset, const std::string& path) {
    TransferFunction tf;
    tf.source = path;
    const json& points = preset.at("Points");
    if (!points.is_array() || points.size() % 4 != 0 || points.empty())
        throw InputError(path, "ParaView \"Points\" must hold x, alpha, midpoint, sharpness quadruples");
    for (std::size_t i = 0; i < points.size(); i += 4)
        tf.opacity.push_back({number(points[i], path, "Points[" + std::to_string(i) + "]"),
                              number(points[i + 1], path, "Points[" + std::to_string(i + 1) + "]")});
    if (preset.contains("RGBPoints")) {
        const json& rgb = preset.at("RGBPoints");
        if (!rgb.is_array() || rgb.size() % 4 != 0)
            throw InputError(path, "ParaView \"RGBPoints\" must hold x, r, g, b quadruples");
        for (std::size_t i = 0; i < rgb.size(); i += 4)
            tf.color.push_back({number(rgb[i], path, "RGBPoints"),
                                {number(rgb[i + 1], path, "RGBPoints"), number(rgb[i + 2], path, "RGBPoints"),
                                 number(rgb[i + 3], path, "RGBPoints")}});
    }
    auto normalise = [](auto& pts) {
        if (pts.empty()) return;
        double lo = pts.front().x, hi = pts.front().x;
        for (const auto& p : pts) lo = std::min(lo, p.x), hi = std::max(hi, p.x);
        for (auto& p : pts) p.x = hi > lo ? (p.x - lo) / (hi - lo) : 0.0;
    };
    for (const auto& p : tf.opacity)
        if (!std::isfinite(p.x)) throw InputError(path, "opacity control point x is NaN or infinite");
    normalise(tf.opacity);
    normalise(tf.color);
    return tf;
}

TransferFunction from_ours(const json& doc, const std::string& path) {
    TransferFunction tf;
    tf.source = path;
    if (doc.contains("space")) {
        const std::string space = doc.at("space").is_string() ? doc.at("space").get<std::string>() : "";
        if (space == "data") tf.data_space = true;
        else if (space != "normalized" && space != "normalised")
            throw InputError(path, "\"space\" must be \"data\" or \"normalized\"");
    }
    const json& opacity = doc.at("opacity");
    if (!opacity.is_array() || opacity.empty()) throw InputError(path, "\"opacity\" must be a non-empty list of [x, alpha]");
    for (std::size_t i = 0; i < opacity.size(); ++i) {
        const json& p = opacity[i];
        if (!p.is_array() || p.size() != 2) throw InputError(path, "opacity point " + std::to_string(i) + " is not [x, alpha]");
        tf.opacity.push_back({number(p[0], path, "opacity point " + std::to_string(i) + " x"),
                              number(p[1], path, "opacity point " + std::to_string(i) + " alpha")});
    }
    if (doc.contains("color")) {
        const json& color = doc.at("color");
        if (!color.is_array()) throw InputError(path, "\"color\" must be a list of [x, r, g, b]");
        for (std::size_t i = 0; i < color.size(); ++i) {
            const json& p = color[i];
            if (!p.is_array() || p.size() != 4) throw InputError(path, "color point " + std::to_string(i) + " is not [x, r, g, b]");
            const std::string w = "color point " + std::to_string(i);
            tf.color.push_back({number(p[0], path, w), {number(p[1], path, w), number(p[2], path, w), number(p[3], path, w)}});
        }
    }
    return tf;
}

template <typename Point, typename Value>
double interpolate(const std::vector<Point>& pts, double x, Value value) {
    if (x <= pts.front().x) return value(pts.front());
    if (x >= pts.back().x) return value(pts.back());
    const auto upper = std::upper_bound(pts.begin(), pts.end(), x, [](double v, const Point& p) { return v < p.x; });
    const Point& p1 = *upper;
    const Point& p0 = *(upper - 1);
    if (p1.x == p0.x) return value(p1);
    const double w = (x - p0.x) / (p1.x - p0.x);
    return (1 - w) * value(p0) + w * value(p1);
}

}  // namespace

TransferFunction ramp_transfer_function() {
    TransferFunction tf;
    tf.opacity = {{0.0, 0.0}, {1.0, 1.0}};
    tf.source = "ramp";
    return tf;
}

void validate(const TransferFunction& tf, const std::string& what) {
    if (tf.opacity.empty()) throw InputError(what, "has no opacity control points");
    for (std::size_t i = 0; i < tf.opacity.size(); ++i) {
        const auto& p = tf.opacity[i];
        const std::string at = "opacity point " + std::to_string(i);
        if (!std::isfinite(p.x) || !std::isfinite(p.alpha)) throw InputError(what, at + " has a NaN or infinite value");
        if (p.alpha < 0.0 || p.alpha > 1.0) throw InputError(what, at + " has alpha " + std::to_string(p.alpha) + " outside [0, 1]");
        if (i > 0 && p.x < tf.opacity[i - 1].x) throw InputError(what, at + " has x smaller than the point before (x must be sorted)");
    }
    for (std::size_t i = 0; i < tf.color.size(); ++i) {
        const auto& p = tf.color[i];
        const std::string at = "color point " + std::to_string(i);
        if (!std::isfinite(p.x)) throw InputError(what, at + " has a NaN or infinite x");
        for (double c : p.rgb)
            if (!std::isfinite(c) || c < 0.0 || c > 1.0) throw InputError(what, at + " has a colour outside [0, 1]");
        if (i > 0 && p.x < tf.color[i - 1].x) throw InputError(what, at + " has x smaller than the point before (x must be sorted)");
    }
}

TransferFunction read_transfer_function(const std::string& path) {
    json doc = read_json_file(path, "transfer function file");
    TransferFunction tf;
    try {
        if (doc.is_array()) {
            if (doc.empty() || !doc.front().is_object()) throw InputError(path, "is an empty ParaView preset list");
            tf = from_paraview(doc.front(), path);
        } else if (doc.is_object() && doc.contains("Points")) {
            tf = from_paraview(doc, path);
        } else if (doc.is_object() && doc.contains("opacity")) {
            tf = from_ours(doc, path);
        } else {
            throw InputError(path, "is neither a vishist TF ({\"opacity\": [[x, alpha], ...]}) nor a ParaView preset");
        }
    } catch (const json::exception& e) {
        throw InputError(path, std::string("malformed transfer function: ") + e.what());
    }
    validate(tf, path);
    return tf;
}

void write_transfer_function(const TransferFunction& tf, const std::string& path) {
    json doc;
    doc["space"] = tf.data_space ? "data" : "normalized";
    doc["opacity"] = json::array();
    for (const auto& p : tf.opacity) doc["opacity"].push_back({p.x, p.alpha});
    if (!tf.color.empty()) {
        doc["color"] = json::array();
        for (const auto& p : tf.color) doc["color"].push_back({p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
    }
    write_text_atomically(path, doc.dump(1) + "\n");
}

TfTable sample_table(const TransferFunction& tf, int entries, double lo, double hi) {
    validate(tf, tf.source.empty() ? "transfer function" : tf.source);
    if (entries < 1) throw UsageError("a TF table needs at least one entry");
    std::vector<OpacityPoint> pts = tf.opacity;
    if (tf.data_space)
        for (auto& p : pts) p.x = hi > lo ? (p.x - lo) / (hi - lo) : 0.0;
    TfTable table;
    table.entries = entries;
    table.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        const double a = interpolate(pts, x, [](const OpacityPoint& p) { return p.alpha; });
        table.alpha[i] = std::clamp(a, 0.0, 1.0);
    }
    return table;
}

std::array<double, 3> sample_color(const TransferFunction& tf, double x, double lo, double hi) {
    if (tf.color.empty()) return {1.0, 1.0, 1.0};
    std::vector<ColorPoint> pts = tf.color;
    if (tf.data_space)
        for (auto& p : pts) p.x = hi > lo ? (p.x - lo) / (hi - lo) : 0.0;
    std::array<double, 3> rgb{};
    for (int c = 0; c < 3; ++c) rgb[c] = interpolate(pts, x, [c](const ColorPoint& p) { return p.rgb[c]; });
    return rgb;
}

void validate(const TfTable& table, const std::string& what) {
    if (table.entries < 1 || table.rows < 1 ||
        table.alpha.size() != static_cast<std::size_t>(table.entries) * static_cast<std::size_t>(table.rows))
        throw UsageError(what + ": table size does not match entries x rows");
    for (std::size_t i = 0; i < table.alpha.size(); ++i)
        if (!std::isfinite(table.alpha[i]) || table.alpha[i] < 0.0 || table.alpha[i] > 1.0)
            throw UsageError(what + ": opacity " + std::to_string(i) + " is NaN or outside [0, 1]");
}

}  // namespace vh

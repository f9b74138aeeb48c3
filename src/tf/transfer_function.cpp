// Reading (through tf_import), validating and sampling transfer functions.
#include "tf/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/checked_number.hpp"
#include "io/json_file.hpp"
#include "core/atomic_file.hpp"
#include "tf/tf_import.hpp"

namespace vh {

namespace {

using nlohmann::json;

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
    // Every format vishist imports, told by content (tf/tf_import.hpp); warnings are for the CLI to print.
    return import_transfer_function(path).tf;
}

void write_transfer_function(const TransferFunction& tf, const std::string& path) {
    json doc;
    doc["space"] = tf.data_space ? "data" : "normalized";
    doc["opacity"] = json::array();
    for (const auto& p : tf.opacity) doc["opacity"].push_back({p.x, p.alpha});
    if (tf.opacity_unit_distance > 0.0) doc["opacity_unit_distance"] = tf.opacity_unit_distance;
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
    // After the interpolation, as VTK corrects each sample's interpolated opacity (docs/semantics.md).
    if (tf.opacity_unit_distance > 0.0 && tf.reference_step > 0.0)
        for (double& a : table.alpha) a = opacity_for_reference_step(a, tf.opacity_unit_distance, tf.reference_step);
    return table;
}

void bind_reference_step(TransferFunction& tf, const std::array<double, 3>& spacing) {
    tf.reference_step = std::min({spacing[0], spacing[1], spacing[2]});
}

double opacity_for_reference_step(double alpha, double unit_distance, double reference_step) {
    if (alpha >= 1.0) return 1.0;
    return std::clamp(-std::expm1(reference_step / unit_distance * std::log1p(-alpha)), 0.0, 1.0);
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

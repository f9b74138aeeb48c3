// Request bodies of the studio API to the public API's values (see request_json.hpp).
#include "serve/request_json.hpp"

#include <algorithm>
#include <limits>

#include "api/conversions.hpp"
#include "core/checked_number.hpp"
#include "core/error.hpp"
#include "io/histogram_json.hpp"
#include "tf/tf_import.hpp"

namespace vh::serve {

using nlohmann::json;

json parse_body(const std::string& body) {
    json doc;
    try {
        doc = json::parse(body);
    } catch (const json::parse_error& e) {  // the library's own text is not for users: say where the JSON breaks
        throw InputError(kRequest, "malformed JSON at byte " + std::to_string(e.byte) + " (docs/studio.md)");
    }
    if (!doc.is_object()) throw InputError(kRequest, "the body must be a JSON object, not " + std::string(doc.type_name()));
    return doc;
}

double number_member(const json& body, const std::string& key, double fallback, double lo, double hi) {
    if (!body.contains(key)) return fallback;
    return checked_double(body.at(key), kRequest, key, lo, hi);
}

int integer_member(const json& body, const std::string& key, int fallback, int lo, int hi) {
    if (!body.contains(key)) return fallback;
    return checked_integer<int>(body.at(key), kRequest, key, lo, hi);
}

std::string string_member(const json& body, const std::string& key, const std::string& fallback) {
    if (!body.contains(key)) return fallback;
    const json& v = body.at(key);
    if (!v.is_string()) throw InputError(kRequest, "\"" + key + "\" is " + std::string(v.type_name()) + ", not a string");
    return v.get<std::string>();
}

bool bool_member(const json& body, const std::string& key, bool fallback) {
    if (!body.contains(key)) return fallback;
    const json& v = body.at(key);
    if (!v.is_boolean()) throw InputError(kRequest, "\"" + key + "\" is " + std::string(v.type_name()) + ", not true or false");
    return v.get<bool>();
}

std::pair<double, double> pair_member(const json& body, const std::string& key) {
    const json& v = body.at(key);
    if (!v.is_array() || v.size() != 2) throw InputError(kRequest, "\"" + key + "\" must be a list of 2 numbers");
    return {checked_finite(v[0], kRequest, key + "[0]"), checked_finite(v[1], kRequest, key + "[1]")};
}

vishist::TransferFunction request_tf(const json& body) {
    const std::string name = string_member(body, "tf_name", "studio");
    if (!body.contains("tf") || body.at("tf").is_null()) {
        vishist::TransferFunction ramp = vishist::detail::from_internal(ramp_transfer_function());
        ramp.source = body.contains("tf_name") ? name : ramp.source;
        return ramp;
    }
    const json& tf = body.at("tf");
    if (!tf.is_object() && !tf.is_array())
        throw InputError(kRequest, "\"tf\" is " + std::string(tf.type_name()) + ", not a TF object (docs/formats.md)");
    ImportedTf imported = import_transfer_function_text(tf.dump(), name);
    if (imported.tf.opacity_unit_distance > 0.0)
        throw InputError(name, "opacities per a unit distance (scalarOpacityUnitDistance) are not taken by the studio "
                               "API; import the file through /api/tf/import, which converts them");
    imported.tf.source = name;
    return vishist::detail::from_internal(imported.tf);
}

vishist::View request_view(const json& body, const std::string& key) {
    if (!body.contains(key)) return {};
    const auto [yaw, pitch] = pair_member(body, key);
    return {yaw, pitch};
}

std::vector<vishist::View> request_views(const json& body) {
    if (!body.contains("views")) throw InputError(kRequest, "has no \"views\" ([[yaw, pitch], ...])");
    const json& views = body.at("views");
    if (!views.is_array() || views.empty() || views.size() > kMaxViews)
        throw InputError(kRequest, "\"views\" must be a list of 1 to " + std::to_string(kMaxViews) + " [yaw, pitch] pairs");
    std::vector<vishist::View> out;
    for (std::size_t i = 0; i < views.size(); ++i) {
        const std::string at = "views[" + std::to_string(i) + "]";
        const json& v = views[i];
        if (!v.is_array() || v.size() != 2) throw InputError(kRequest, "\"" + at + "\" must be [yaw, pitch]");
        out.push_back({checked_finite(v[0], kRequest, at + "[0]"), checked_finite(v[1], kRequest, at + "[1]")});
    }
    return out;
}

namespace {

const json& settings_object(const json& body) {
    static const json empty = json::object();
    if (!body.contains("settings")) return empty;
    const json& s = body.at("settings");
    if (!s.is_object()) throw InputError(kRequest, "\"settings\" is " + std::string(s.type_name()) + ", not an object");
    return s;
}

void refuse_unknown_keys(const json& s, const std::vector<std::string>& known) {
    for (const auto& [key, value] : s.items())
        if (std::find(known.begin(), known.end(), key) == known.end()) {
            std::string list;
            for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
            throw InputError(kRequest, "\"settings\" has the unknown key \"" + key + "\" (known: " + list + ")");
        }
}

}  // namespace

vishist::HistogramSettings request_settings(const json& body) {
    const json& s = settings_object(body);
    std::vector<std::string> known;
    for (const HistogramSetting& row : histogram_settings()) known.push_back(row.name);
    for (const char* answer_key : {"image", "samples_per_ray", "tf"}) known.emplace_back(answer_key);
    refuse_unknown_keys(s, known);
    try {
        // Every row of the settings table (histogram_settings.def), read and checked as the histogram file's.
        const HistogramSettings internal = histogram_settings_from_json(s, kRequest, false);
        validate(internal);
        return vishist::detail::from_internal(internal);
    } catch (const json::exception&) {
        throw InputError(kRequest, "\"settings\" holds a value of the wrong kind (docs/studio.md)");
    }
}

vishist::RenderSettings request_render_settings(const json& body) {
    const vishist::HistogramSettings h = request_settings(body);
    vishist::RenderSettings r;
    r.step = h.step;
    r.ray_spacing = h.ray_spacing;
    r.tf_entries = h.tf_entries;
    r.interpolation = h.interpolation;
    r.range = h.range;
    r.precision = h.precision;
    r.shading = bool_member(body, "shading", false);
    if (body.contains("background")) {
        const json& b = body.at("background");
        if (!b.is_array() || b.size() != 3) throw InputError(kRequest, "\"background\" must be [r, g, b]");
        for (int c = 0; c < 3; ++c)
            r.background[c] = checked_double(b[c], kRequest, "background[" + std::to_string(c) + "]", 0.0, 1.0);
    }
    return r;
}

std::optional<std::pair<int, int>> request_size(const json& body) {
    if (!body.contains("size") || body.at("size").is_null()) return std::nullopt;
    const json& s = body.at("size");
    if (!s.is_array() || s.size() != 2) throw InputError(kRequest, "\"size\" must be [width, height]");
    return std::make_pair(checked_integer<int>(s[0], kRequest, "size[0]", 1, kMaxImageSide),
                          checked_integer<int>(s[1], kRequest, "size[1]", 1, kMaxImageSide));
}

}  // namespace vh::serve

// Histogram files: the JSON of `vishist histogram` (and its CSV twin), written atomically, read back with checks.
#include "io/histogram_json.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>
#include <variant>
#include <unistd.h>

#include "core/error.hpp"
#include "core/checked_number.hpp"
#include "io/json_file.hpp"

namespace vh {

using nlohmann::json;

namespace {

// A setting as the histogram file writes it (histogram_settings.def's kFile rows).
json setting_json(const SettingValue& value) {
    return std::visit([](const auto& v) -> json {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, ValueRange>)
            return v ? json{v->first, v->second} : json(nullptr);
        else
            return v;
    }, value);
}

// A setting read back, checked by its row's rule: a length any positive number, other numbers the rule's range.
SettingValue read_setting(const HistogramSetting& row, const json& value, const std::string& what) {
    const std::string key = "settings." + row.name;
    switch (row.rule.kind) {
        case SettingKind::Integer:
            return checked_integer<std::int64_t>(value, what, key, static_cast<std::int64_t>(row.rule.lo),
                                                 static_cast<std::int64_t>(row.rule.hi));
        case SettingKind::Real:
            return row.rule.any_positive_in_files
                       ? checked_double(value, what, key, std::numeric_limits<double>::min(),
                                        std::numeric_limits<double>::max())
                       : checked_double(value, what, key, row.rule.lo, row.rule.hi);
        case SettingKind::Choice: return value.get<std::string>();  // set() checks the name
        case SettingKind::Flag: return value.get<bool>();
        case SettingKind::ValueRange:
            if (value.is_null()) return ValueRange{};
            return ValueRange{std::pair{checked_finite(value.at(0), what, key + "[0]"),
                                        checked_finite(value.at(1), what, key + "[1]")}};
    }
    throw InputError(what, "\"" + key + "\" has a kind of setting the reader does not know");
}

}  // namespace

json to_json(const HistogramRun& run) {
    json doc;
    doc["volume"] = {{"path", run.volume_path}, {"dims", run.dims}, {"spacing", run.spacing},
                     {"type", run.voxel_type}, {"range", {run.range.first, run.range.second}}};
    json settings = {{"image", {run.image_width, run.image_height}},
                     {"samples_per_ray", run.samples_per_ray},
                     {"tf", run.tf_source}};
    for (const HistogramSetting& row : histogram_settings())
        if (row.in_file()) settings[row.name] = setting_json(row.get(run.settings));
    if (!run.plan.is_null()) settings["plan"] = run.plan;
    doc["settings"] = std::move(settings);
    doc["device"] = run.device;
    doc["views"] = json::array();
    for (const ViewHistogram& h : run.views) {
        double vis_total = 0.0;
        for (double v : h.visibility_sum) vis_total += v;
        doc["views"].push_back({{"yaw", h.view.yaw},
                                {"pitch", h.view.pitch},
                                {"visibility", h.visibility},
                                {"visibility_sum", h.visibility_sum},
                                {"count", h.count},
                                {"ray_opacity_sum", h.ray_opacity_sum},
                                {"visibility_total", vis_total},
                                {"terminated_rays", h.terminated_rays},
                                {"ert_bound", h.ert_bound}});
    }
    doc["timing_ms"] = run.timing_ms;
    return doc;
}

HistogramSettings histogram_settings_from_json(const json& s, const std::string& what, bool file_rows_only) {
    if (!s.is_object()) throw InputError(what, "\"settings\" is not an object");
    HistogramSettings settings;
    for (const HistogramSetting& row : histogram_settings())
        if ((!file_rows_only || row.in_file()) && s.contains(row.name))
            row.set(settings, read_setting(row, s.at(row.name), what));
    return settings;
}

namespace {

std::vector<double> number_list(const json& value, const std::string& what, const std::string& key) {
    if (!value.is_array()) throw InputError(what, "\"" + key + "\" is not a list");
    std::vector<double> out;
    out.reserve(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
        if (!value[i].is_number()) throw InputError(what, "\"" + key + "\"[" + std::to_string(i) + "] is not a number");
        const double v = value[i].get<double>();
        if (!std::isfinite(v)) throw InputError(what, "\"" + key + "\"[" + std::to_string(i) + "] is NaN or infinite");
        if (v < 0.0) throw InputError(what, "\"" + key + "\"[" + std::to_string(i) + "] is negative");
        out.push_back(v);
    }
    return out;
}

}  // namespace

HistogramRun histogram_run_from_json(const json& doc, const std::string& what) {
    HistogramRun run;
    constexpr std::int64_t kMaxDim = std::int64_t{1} << 31;
    constexpr int kMaxImageSide = 1 << 24;
    const double kTiny = std::numeric_limits<double>::min();
    const double kHuge = std::numeric_limits<double>::max();
    try {
        if (!doc.is_object() || !doc.contains("views") || !doc.at("views").is_array())
            throw InputError(what, "is not a histogram file (no \"views\" list)");
        if (doc.contains("volume")) {
            const json& v = doc.at("volume");
            run.volume_path = v.value("path", "");
            if (v.contains("dims")) {
                const json& d = v.at("dims");
                if (!d.is_array() || d.size() != 3) throw InputError(what, "\"volume.dims\" is not a list of 3 sizes");
                for (int a = 0; a < 3; ++a)
                    run.dims[a] = checked_integer<std::int64_t>(d[a], what, "volume.dims[" + std::to_string(a) + "]", 1, kMaxDim);
            }
            if (v.contains("spacing")) {
                const json& sp = v.at("spacing");
                if (!sp.is_array() || sp.size() != 3) throw InputError(what, "\"volume.spacing\" is not a list of 3 numbers");
                for (int a = 0; a < 3; ++a)
                    run.spacing[a] = checked_double(sp[a], what, "volume.spacing[" + std::to_string(a) + "]", kTiny, kHuge);
            }
            run.voxel_type = v.value("type", "");
            if (v.contains("range")) {
                const json& r = v.at("range");
                if (!r.is_array() || r.size() != 2) throw InputError(what, "\"volume.range\" is not [lo, hi]");
                run.range = {checked_finite(r[0], what, "volume.range[0]"), checked_finite(r[1], what, "volume.range[1]")};
            }
        }
        if (doc.contains("settings")) {
            const json& s = doc.at("settings");
            run.settings = histogram_settings_from_json(s, what);
            if (s.contains("image")) {
                const json& im = s.at("image");
                if (!im.is_array() || im.size() != 2) throw InputError(what, "\"settings.image\" is not [width, height]");
                run.image_width = checked_integer<int>(im[0], what, "settings.image[0]", 0, kMaxImageSide);
                run.image_height = checked_integer<int>(im[1], what, "settings.image[1]", 0, kMaxImageSide);
            }
            if (s.contains("samples_per_ray"))
                run.samples_per_ray = checked_integer<int>(s.at("samples_per_ray"), what, "settings.samples_per_ray", 0,
                                                           std::numeric_limits<int>::max());
            run.tf_source = s.value("tf", "");
            if (s.contains("plan")) run.plan = s.at("plan");
        }
        run.device = doc.value("device", "");
        for (std::size_t i = 0; i < doc.at("views").size(); ++i) {
            const json& v = doc.at("views")[i];
            const std::string at = "views[" + std::to_string(i) + "]";
            if (!v.is_object()) throw InputError(what, at + " is not an object");
            ViewHistogram h;
            if (v.contains("yaw")) h.view.yaw = checked_finite(v.at("yaw"), what, at + ".yaw");
            if (v.contains("pitch")) h.view.pitch = checked_finite(v.at("pitch"), what, at + ".pitch");
            if (!v.contains("visibility")) throw InputError(what, at + " has no \"visibility\"");
            h.visibility = number_list(v.at("visibility"), what, at + ".visibility");
            if (v.contains("visibility_sum")) h.visibility_sum = number_list(v.at("visibility_sum"), what, at + ".visibility_sum");
            if (v.contains("count")) {
                const json& c = v.at("count");
                if (!c.is_array()) throw InputError(what, "\"" + at + ".count\" is not a list");
                for (std::size_t b = 0; b < c.size(); ++b)
                    h.count.push_back(checked_integer<std::uint64_t>(c[b], what, at + ".count[" + std::to_string(b) + "]", 0,
                                                                     std::numeric_limits<std::uint64_t>::max()));
            }
            const std::size_t bins = h.visibility.size();
            if ((!h.visibility_sum.empty() && h.visibility_sum.size() != bins) || (!h.count.empty() && h.count.size() != bins))
                throw InputError(what, at + " has lists of different lengths");
            if (v.contains("ray_opacity_sum"))
                h.ray_opacity_sum = checked_double(v.at("ray_opacity_sum"), what, at + ".ray_opacity_sum", 0.0, kHuge);
            if (v.contains("terminated_rays"))
                h.terminated_rays = checked_integer<std::uint64_t>(v.at("terminated_rays"), what, at + ".terminated_rays", 0,
                                                                   std::numeric_limits<std::uint64_t>::max());
            if (v.contains("ert_bound")) h.ert_bound = checked_double(v.at("ert_bound"), what, at + ".ert_bound", 0.0, kHuge);
            run.views.push_back(std::move(h));
        }
        if (doc.contains("timing_ms")) run.timing_ms = doc.at("timing_ms");
    } catch (const json::exception&) {  // the library's own text is not for users
        throw InputError(what, "malformed histogram file (a key is missing or holds the wrong kind of value; "
                               "see docs/formats.md)");
    } catch (const UsageError& e) {
        throw InputError(what, e.what());
    }
    return run;
}

void write_histogram_json(const HistogramRun& run, const std::string& path) {
    write_text_atomically(path, to_json(run).dump(1) + "\n");
}

void write_histogram_csv(const HistogramRun& run, const std::string& path) {
    std::ostringstream out;
    out.precision(17);
    out << "view,yaw,pitch,bin,visibility,visibility_sum,count\n";
    for (std::size_t v = 0; v < run.views.size(); ++v) {
        const ViewHistogram& h = run.views[v];
        for (std::size_t b = 0; b < h.visibility.size(); ++b)
            out << v << ',' << h.view.yaw << ',' << h.view.pitch << ',' << b << ',' << h.visibility[b] << ','
                << (b < h.visibility_sum.size() ? h.visibility_sum[b] : 0.0) << ','
                << (b < h.count.size() ? h.count[b] : 0) << '\n';
    }
    write_text_atomically(path, out.str());
}

HistogramRun read_histogram_json(const std::string& path) {
    json doc = read_json_file(path, "histogram file");
    return histogram_run_from_json(doc, path);
}

}  // namespace vh

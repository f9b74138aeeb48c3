// Histogram files: the JSON of `vishist histogram` (and its CSV twin), written atomically, read back with checks.
#include "io/histogram_json.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "core/error.hpp"
#include "io/json_file.hpp"

namespace vh {

using nlohmann::json;

json to_json(const HistogramRun& run) {
    json doc;
    doc["volume"] = {{"path", run.volume_path}, {"dims", run.dims}, {"spacing", run.spacing},
                     {"type", run.voxel_type}, {"range", {run.range.first, run.range.second}}};
    const HistogramSettings& s = run.settings;
    doc["settings"] = {{"bins", s.bins},
                       {"tf_entries", s.tf_entries},
                       {"step", s.step},
                       {"ray_spacing", s.ray_spacing},
                       {"ert", s.ert},
                       {"interpolation", to_string(s.interpolation)},
                       {"image", {run.image_width, run.image_height}},
                       {"samples_per_ray", run.samples_per_ray},
                       {"tf", run.tf_source}};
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
    try {
        if (!doc.is_object() || !doc.contains("views") || !doc.at("views").is_array())
            throw InputError(what, "is not a histogram file (no \"views\" list)");
        if (doc.contains("volume")) {
            const json& v = doc.at("volume");
            run.volume_path = v.value("path", "");
            if (v.contains("dims")) run.dims = v.at("dims").get<std::array<std::int64_t, 3>>();
            if (v.contains("spacing")) run.spacing = v.at("spacing").get<std::array<double, 3>>();
            run.voxel_type = v.value("type", "");
            if (v.contains("range")) run.range = {v.at("range").at(0).get<double>(), v.at("range").at(1).get<double>()};
        }
        if (doc.contains("settings")) {
            const json& s = doc.at("settings");
            run.settings.bins = s.value("bins", 32);
            run.settings.tf_entries = s.value("tf_entries", 256);
            run.settings.step = s.value("step", 1.0);
            run.settings.ray_spacing = s.value("ray_spacing", 1.0);
            run.settings.ert = s.value("ert", 0.0);
            run.settings.interpolation = parse_interpolation(s.value("interpolation", std::string("trilinear")));
            if (s.contains("image")) {
                run.image_width = s.at("image").at(0).get<int>();
                run.image_height = s.at("image").at(1).get<int>();
            }
            run.samples_per_ray = s.value("samples_per_ray", 0);
            run.tf_source = s.value("tf", "");
        }
        run.device = doc.value("device", "");
        for (std::size_t i = 0; i < doc.at("views").size(); ++i) {
            const json& v = doc.at("views")[i];
            const std::string at = "views[" + std::to_string(i) + "]";
            ViewHistogram h;
            h.view.yaw = v.value("yaw", 0.0);
            h.view.pitch = v.value("pitch", 0.0);
            if (!v.contains("visibility")) throw InputError(what, at + " has no \"visibility\"");
            h.visibility = number_list(v.at("visibility"), what, at + ".visibility");
            if (v.contains("visibility_sum")) h.visibility_sum = number_list(v.at("visibility_sum"), what, at + ".visibility_sum");
            if (v.contains("count"))
                for (double c : number_list(v.at("count"), what, at + ".count")) h.count.push_back(static_cast<std::uint64_t>(c));
            const std::size_t bins = h.visibility.size();
            if ((!h.visibility_sum.empty() && h.visibility_sum.size() != bins) || (!h.count.empty() && h.count.size() != bins))
                throw InputError(what, at + " has lists of different lengths");
            h.ray_opacity_sum = v.value("ray_opacity_sum", 0.0);
            h.terminated_rays = v.value("terminated_rays", std::uint64_t{0});
            h.ert_bound = v.value("ert_bound", 0.0);
            run.views.push_back(std::move(h));
        }
        if (doc.contains("timing_ms")) run.timing_ms = doc.at("timing_ms");
    } catch (const json::exception& e) {
        throw InputError(what, std::string("malformed histogram file: ") + e.what());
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

// Goal histograms (docs/semantics.md, Goals) and the goal file.
#include "search/goal.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "analysis/distance.hpp"
#include "core/error.hpp"
#include "core/checked_number.hpp"
#include "io/json_file.hpp"
#include "io/histogram_json.hpp"

namespace vh {

using nlohmann::json;

void validate(const GoalAmount& amount) {
    if (amount.kind == GoalKind::Curve) {
        if (amount.curve.empty()) throw UsageError("--curve: the curve has no control points");
        for (std::size_t i = 0; i < amount.curve.size(); ++i) {
            const CurvePoint& p = amount.curve[i];
            const std::string at = "--curve: point " + std::to_string(i) + " ";
            if (!std::isfinite(p.x) || p.x < 0.0 || p.x > 1.0) throw UsageError(at + "has x outside [0, 1]");
            if (!std::isfinite(p.factor) || p.factor < 0.0) throw UsageError(at + "has a factor that is not a number >= 0");
            if (i > 0 && p.x < amount.curve[i - 1].x) throw UsageError(at + "is not in ascending x");
        }
        return;
    }
    if (!std::isfinite(amount.value))
        throw UsageError(std::string(amount.kind == GoalKind::Scale ? "--scale" : "--add") + " must be a finite number");
    if (amount.kind == GoalKind::Scale && amount.value < 0.0)
        throw UsageError("--scale F must be >= 0 (F > 1 asks for more visibility, F < 1 for less)");
}

double curve_factor(const std::vector<CurvePoint>& curve, double x) {
    if (curve.empty()) return 1.0;
    if (x < curve.front().x) return curve.front().factor;
    if (x >= curve.back().x) return curve.back().factor;
    // The first point with px > x (x lies inside, so it exists and has a predecessor with px <= x).
    const auto hi = std::upper_bound(curve.begin(), curve.end(), x,
                                     [](double v, const CurvePoint& p) { return v < p.x; });
    const CurvePoint& b = *hi;
    const CurvePoint& a = *(hi - 1);
    const double t = (x - a.x) / (b.x - a.x);
    return a.factor + t * (b.factor - a.factor);
}

Interval curve_interval(const std::vector<CurvePoint>& curve, int bins) {
    int lo = -1, hi = -1;
    for (int b = 0; b < bins; ++b)
        if (curve_factor(curve, (b + 0.5) / bins) != 1.0) {
            if (lo < 0) lo = b;
            hi = b;
        }
    if (lo < 0) return {0.0, 1.0};
    // The bin centres: cell_meets picks exactly bins lo .. hi.
    return {(lo + 0.5) / bins, (hi + 0.5) / bins};
}

std::vector<CurvePoint> read_curve_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open the curve file");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string body = text.str();
    std::vector<CurvePoint> curve;
    const auto first = body.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && (body[first] == '[' || body[first] == '{')) {
        json doc;
        try {
            doc = json::parse(body);
        } catch (const json::exception&) {
            throw InputError(path, "is not valid JSON (a curve is [[x, factor], ...])");
        }
        const json& points = doc.is_object() ? doc.value("points", json()) : doc;
        if (!points.is_array()) throw InputError(path, "has no list of [x, factor] points");
        for (const json& p : points) {
            if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
                throw InputError(path, "holds a point that is not [x, factor]");
            curve.push_back({p[0].get<double>(), p[1].get<double>()});
        }
    } else {
        std::istringstream lines(body);
        std::string line;
        int number = 0;
        while (std::getline(lines, line)) {
            ++number;
            if (!line.empty() && line.back() == '\r') line.pop_back();
            if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#')
                continue;
            const auto comma = line.find(',');
            double x = 0, f = 0;
            std::size_t used_x = 0, used_f = 0;
            bool ok = comma != std::string::npos;
            if (ok) {
                try {
                    const std::string xs = line.substr(0, comma), fs = line.substr(comma + 1);
                    x = std::stod(xs, &used_x);
                    f = std::stod(fs, &used_f);
                    ok = xs.find_first_not_of(" \t", used_x) == std::string::npos &&
                         fs.find_first_not_of(" \t", used_f) == std::string::npos;
                } catch (const std::exception&) {
                    ok = false;
                }
            }
            if (!ok) {
                if (curve.empty() && number == 1) continue;  // a header line
                throw InputError(path, "line " + std::to_string(number) + " is not \"x,factor\"");
            }
            curve.push_back({x, f});
        }
    }
    try {
        validate(GoalAmount{GoalKind::Curve, 1.0, curve});
    } catch (const UsageError& e) {
        throw InputError(path, e.what());
    }
    return curve;
}

std::vector<double> make_goal(const std::vector<double>& current, const Interval& interval, const GoalAmount& amount) {
    validate(interval);
    validate(amount);
    validate_histogram(current, "current histogram");
    std::vector<double> goal = current;
    if (amount.kind == GoalKind::Curve) {
        const double bins = static_cast<double>(current.size());
        for (std::size_t b = 0; b < goal.size(); ++b) goal[b] *= curve_factor(amount.curve, (b + 0.5) / bins);
        return goal;
    }
    for (int b : interval_bins(static_cast<int>(current.size()), interval)) {
        double& g = goal[static_cast<std::size_t>(b)];
        g = amount.kind == GoalKind::Scale ? amount.value * g : std::max(0.0, g + amount.value);
    }
    return goal;
}

std::optional<double> interval_increase(const std::vector<double>& h, const std::vector<double>& start,
                                        const Interval& interval) {
    const double base = interval_mass(start, interval);
    if (!(base > 0.0)) return std::nullopt;
    return interval_mass(h, interval) / base;
}

GoalFile make_goal_file(const HistogramRun& run, const std::vector<std::size_t>& picked, const Interval& interval,
                        const GoalAmount& amount, const std::string& source) {
    GoalFile goal;
    for (std::size_t v : picked) {
        const ViewHistogram& h = run.views.at(v);
        goal.views.push_back({h.view, make_goal(h.visibility, interval, amount), h.visibility});
    }
    goal.current = goal.views.front().current;
    goal.goal = goal.views.front().goal;
    goal.view = goal.views.front().view;
    goal.interval = interval;
    goal.amount = amount;
    goal.source = source;
    const HistogramSettings& s = run.settings;
    goal.settings = {{"bins", s.bins}, {"tf_entries", s.tf_entries}, {"step", s.step}, {"ray_spacing", s.ray_spacing},
                     {"interpolation", to_string(s.interpolation)}, {"tf", run.tf_source}, {"volume", run.volume_path}};
    return goal;
}

json to_json(const GoalFile& g) {
    json doc;
    doc["kind"] = "vishist-goal";
    doc["source"] = g.source;
    doc["interval"] = {g.interval.x0, g.interval.x1};
    if (g.amount.kind == GoalKind::Curve) {
        json points = json::array();
        for (const CurvePoint& p : g.amount.curve) points.push_back({p.x, p.factor});
        doc["curve"] = points;
    } else {
        doc[g.amount.kind == GoalKind::Scale ? "scale" : "add"] = g.amount.value;
    }
    doc["view"] = {{"yaw", g.view.yaw}, {"pitch", g.view.pitch}};
    doc["bins"] = g.goal.size();
    doc["goal"] = g.goal;
    doc["current"] = g.current;
    doc["settings"] = g.settings;
    if (g.views.size() <= 1) {
        doc["views"] = json::array({{{"yaw", g.view.yaw}, {"pitch", g.view.pitch}, {"visibility", g.goal}}});
    } else {
        doc["views"] = json::array();
        for (const GoalView& v : g.views)
            doc["views"].push_back(
                {{"yaw", v.view.yaw}, {"pitch", v.view.pitch}, {"visibility", v.goal}, {"current", v.current}});
    }
    return doc;
}

void write_goal_file(const GoalFile& goal, const std::string& path) { write_text_atomically(path, to_json(goal).dump(1) + "\n"); }

namespace {

std::vector<double> histogram_list(const json& doc, const char* key, const std::string& path) {
    if (!doc.contains(key) || !doc.at(key).is_array()) throw InputError(path, std::string("goal file has no \"") + key + "\" list");
    std::vector<double> out;
    for (const json& v : doc.at(key)) {
        if (!v.is_number()) throw InputError(path, std::string("\"") + key + "\" holds a value that is not a number");
        out.push_back(checked_double(v, path, std::string(key) + "[" + std::to_string(out.size()) + "]", 0.0,
                                     std::numeric_limits<double>::max()));
    }
    try {
        validate_histogram(out, std::string("\"") + key + "\"");
    } catch (const UsageError& e) {
        throw InputError(path, e.what());
    }
    return out;
}

}  // namespace

GoalFile read_goal_file(const std::string& path) {
    json doc = read_json_file(path, "goal file");
    if (!doc.is_object() || doc.value("kind", std::string()) != "vishist-goal")
        throw InputError(path, "is not a goal file (made by `vishist goal`; no \"kind\": \"vishist-goal\")");
    GoalFile g;
    try {
        g.goal = histogram_list(doc, "goal", path);
        if (g.goal.empty()) throw InputError(path, "\"goal\" is empty");
        if (doc.contains("current")) g.current = histogram_list(doc, "current", path);
        if (!g.current.empty() && g.current.size() != g.goal.size())
            throw InputError(path, "\"goal\" and \"current\" have different numbers of bins");
        const json& iv = doc.at("interval");
        if (!iv.is_array() || iv.size() != 2) throw InputError(path, "\"interval\" is not [lo, hi]");
        g.interval = {checked_double(iv[0], path, "interval[0]", 0.0, 1.0), checked_double(iv[1], path, "interval[1]", 0.0, 1.0)};
        validate(g.interval);
        if (doc.contains("scale")) g.amount = {GoalKind::Scale, checked_finite(doc.at("scale"), path, "scale"), {}};
        else if (doc.contains("add")) g.amount = {GoalKind::Add, checked_finite(doc.at("add"), path, "add"), {}};
        else if (doc.contains("curve")) {
            g.amount.kind = GoalKind::Curve;
            const json& curve = doc.at("curve");
            if (!curve.is_array()) throw InputError(path, "\"curve\" is not a list of [x, factor] points");
            for (std::size_t i = 0; i < curve.size(); ++i) {
                const json& p = curve[i];
                if (!p.is_array() || p.size() != 2)
                    throw InputError(path, "\"curve\"[" + std::to_string(i) + "] is not [x, factor]");
                g.amount.curve.push_back({checked_finite(p[0], path, "curve[" + std::to_string(i) + "][0]"),
                                          checked_finite(p[1], path, "curve[" + std::to_string(i) + "][1]")});
            }
        } else throw InputError(path, "goal file has neither \"scale\", \"add\" nor \"curve\"");
        validate(g.amount);
        if (doc.contains("view")) {
            const json& v = doc.at("view");
            if (!v.is_object()) throw InputError(path, "\"view\" is not {\"yaw\": .., \"pitch\": ..}");
            if (v.contains("yaw")) g.view.yaw = checked_finite(v.at("yaw"), path, "view.yaw");
            if (v.contains("pitch")) g.view.pitch = checked_finite(v.at("pitch"), path, "view.pitch");
        }
        g.source = doc.value("source", std::string());
        if (doc.contains("settings")) g.settings = doc.at("settings");
        // A multi-view goal lists V > 1 views, each with its goal ("visibility") and "current"; a single-view goal
        // (every file before multi-view goals) is its top-level goal/current/view.
        const json* views = doc.contains("views") && doc.at("views").is_array() ? &doc.at("views") : nullptr;
        if (views && views->size() > 1) {
            for (std::size_t i = 0; i < views->size(); ++i) {
                const json& v = views->at(i);
                const std::string which = "view " + std::to_string(i);
                GoalView gv;
                if (!v.is_object()) throw InputError(path, which + " is not an object");
                if (v.contains("yaw")) gv.view.yaw = checked_finite(v.at("yaw"), path, which + ".yaw");
                if (v.contains("pitch")) gv.view.pitch = checked_finite(v.at("pitch"), path, which + ".pitch");
                gv.goal = histogram_list(v, "visibility", path);
                if (v.contains("current")) gv.current = histogram_list(v, "current", path);
                if (gv.goal.size() != g.goal.size() || (!gv.current.empty() && gv.current.size() != g.goal.size()))
                    throw InputError(path, which + " has " + std::to_string(gv.goal.size()) + " bins, the goal " +
                                               std::to_string(g.goal.size()));
                g.views.push_back(std::move(gv));
            }
            g.goal = g.views.front().goal;
            g.current = g.views.front().current;
            g.view = g.views.front().view;
        } else {
            g.views.push_back({g.view, g.goal, g.current});
        }
    } catch (const json::exception&) {  // the library's own text is not for users
        throw InputError(path, "malformed goal file (a key is missing or holds the wrong kind of value; "
                               "see docs/formats.md)");
    } catch (const UsageError& e) {
        throw InputError(path, e.what());
    }
    return g;
}

}  // namespace vh

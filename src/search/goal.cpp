// Goal histograms (SPEC §6) and the goal file.
#include "search/goal.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "analysis/distance.hpp"
#include "common/error.hpp"
#include "io/json_file.hpp"
#include "io/histogram_json.hpp"

namespace vh {

using nlohmann::json;

void validate(const Interval& interval) {
    if (!std::isfinite(interval.x0) || !std::isfinite(interval.x1))
        throw UsageError("--interval: X0 and X1 must be finite numbers");
    if (interval.x0 < 0.0 || interval.x1 > 1.0)
        throw UsageError("--interval: X0 and X1 are normalised values and must lie in [0, 1] (got " +
                         std::to_string(interval.x0) + " " + std::to_string(interval.x1) + ")");
    if (interval.x0 > interval.x1)
        throw UsageError("--interval: X0 must not exceed X1 (got " + std::to_string(interval.x0) + " " +
                         std::to_string(interval.x1) + ")");
}

bool cell_meets(int i, int n, const Interval& interval) {
    const double lo = static_cast<double>(i) / n, hi = static_cast<double>(i + 1) / n;
    if (i == n - 1) return lo <= interval.x1;  // the last cell is closed: it holds x = 1
    return lo <= interval.x1 && hi > interval.x0;
}

std::vector<int> interval_bins(int bins, const Interval& interval) {
    std::vector<int> out;
    for (int b = 0; b < bins; ++b)
        if (cell_meets(b, bins, interval)) out.push_back(b);
    return out;
}

double interval_mass(const std::vector<double>& h, const Interval& interval) {
    double sum = 0.0;
    for (int b : interval_bins(static_cast<int>(h.size()), interval)) sum += h[static_cast<std::size_t>(b)];
    return sum;
}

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
    if (x <= curve.front().x) return curve.front().factor;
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
        out.push_back(v.get<double>());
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
        g.interval = {iv.at(0).get<double>(), iv.at(1).get<double>()};
        validate(g.interval);
        if (doc.contains("scale")) g.amount = {GoalKind::Scale, doc.at("scale").get<double>(), {}};
        else if (doc.contains("add")) g.amount = {GoalKind::Add, doc.at("add").get<double>(), {}};
        else if (doc.contains("curve")) {
            g.amount.kind = GoalKind::Curve;
            for (const json& p : doc.at("curve")) g.amount.curve.push_back({p.at(0).get<double>(), p.at(1).get<double>()});
        } else throw InputError(path, "goal file has neither \"scale\", \"add\" nor \"curve\"");
        validate(g.amount);
        if (doc.contains("view")) g.view = {doc.at("view").value("yaw", 0.0), doc.at("view").value("pitch", 0.0)};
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
                gv.view = {v.value("yaw", 0.0), v.value("pitch", 0.0)};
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
    } catch (const json::exception& e) {
        throw InputError(path, std::string("malformed goal file: ") + e.what());
    } catch (const UsageError& e) {
        throw InputError(path, e.what());
    }
    return g;
}

}  // namespace vh

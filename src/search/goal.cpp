// Goal histograms (docs/semantics.md, Goals) and the goal file.
#include "search/goal.hpp"

#include <cmath>
#include <fstream>
#include <limits>

#include "analysis/distance.hpp"
#include "core/error.hpp"
#include "core/checked_number.hpp"
#include "io/json_file.hpp"
#include "io/histogram_json.hpp"

namespace vh {

using nlohmann::json;

void validate(const GoalAmount& amount) {
    if (!std::isfinite(amount.value))
        throw UsageError(std::string(amount.kind == GoalKind::Scale ? "--scale" : "--add") + " must be a finite number");
    if (amount.kind == GoalKind::Scale && amount.value < 0.0)
        throw UsageError("--scale F must be >= 0 (F > 1 asks for more visibility, F < 1 for less)");
}

std::vector<double> make_goal(const std::vector<double>& current, const Interval& interval, const GoalAmount& amount) {
    validate(interval);
    validate(amount);
    validate_histogram(current, "current histogram");
    std::vector<double> goal = current;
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
    doc[g.amount.kind == GoalKind::Scale ? "scale" : "add"] = g.amount.value;
    doc["view"] = {{"yaw", g.view.yaw}, {"pitch", g.view.pitch}};
    doc["bins"] = g.goal.size();
    doc["goal"] = g.goal;
    doc["current"] = g.current;
    doc["settings"] = g.settings;
    doc["views"] = json::array({{{"yaw", g.view.yaw}, {"pitch", g.view.pitch}, {"visibility", g.goal}}});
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
        if (doc.contains("scale")) g.amount = {GoalKind::Scale, checked_finite(doc.at("scale"), path, "scale")};
        else if (doc.contains("add")) g.amount = {GoalKind::Add, checked_finite(doc.at("add"), path, "add")};
        else throw InputError(path, "goal file has neither \"scale\" nor \"add\"");
        validate(g.amount);
        if (doc.contains("view")) {
            const json& v = doc.at("view");
            if (!v.is_object()) throw InputError(path, "\"view\" is not {\"yaw\": .., \"pitch\": ..}");
            if (v.contains("yaw")) g.view.yaw = checked_finite(v.at("yaw"), path, "view.yaw");
            if (v.contains("pitch")) g.view.pitch = checked_finite(v.at("pitch"), path, "view.pitch");
        }
        g.source = doc.value("source", std::string());
        if (doc.contains("settings")) g.settings = doc.at("settings");
    } catch (const json::exception& e) {
        throw InputError(path, std::string("malformed goal file: ") + e.what());
    } catch (const UsageError& e) {
        throw InputError(path, e.what());
    }
    return g;
}

}  // namespace vh

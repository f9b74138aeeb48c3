// Goal histograms (docs/semantics.md, Goals) and the goal file.
#include "search/goal.hpp"

#include <cmath>
#include <fstream>

#include "analysis/distance.hpp"
#include "core/error.hpp"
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
        if (doc.contains("scale")) g.amount = {GoalKind::Scale, doc.at("scale").get<double>()};
        else if (doc.contains("add")) g.amount = {GoalKind::Add, doc.at("add").get<double>()};
        else throw InputError(path, "goal file has neither \"scale\" nor \"add\"");
        validate(g.amount);
        if (doc.contains("view")) g.view = {doc.at("view").value("yaw", 0.0), doc.at("view").value("pitch", 0.0)};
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

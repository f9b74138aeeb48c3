// The search report JSON.
#include "search/search_report.hpp"

#include <cmath>
#include <fstream>

#include "core/error.hpp"

namespace vh {

using nlohmann::json;

namespace {

// +inf and NaN as JSON null (JSON has no infinity).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json optional_number(const std::optional<double>& v) { return v ? number(*v) : json(nullptr); }

}  // namespace

json to_json(const SearchReport& r) {
    json doc;
    doc["method"] = r.method;
    doc["seed"] = r.seed;
    doc["settings"] = r.settings;
    doc["metric"] = r.metric;
    doc["start"] = {{"histogram", r.start}, {"distance", number(r.start_distance)}};
    doc["goal"] = r.goal;
    doc["result"] = {{"histogram", r.result}, {"distance", number(r.result_distance)}};
    doc["interval"] = {r.interval.x0, r.interval.x1};
    doc["increase_asked"] = optional_number(r.increase_asked);
    doc["increase_reached"] = optional_number(r.increase_reached);
    doc["evaluations"] = r.evaluations;
    doc["wall_seconds"] = r.wall_seconds;
    doc["generations"] = json::array();
    for (const GaGeneration& g : r.generations) doc["generations"].push_back({{"best", number(g.best)}, {"mean", number(g.mean)}});
    for (auto it = r.extra.begin(); it != r.extra.end(); ++it) doc[it.key()] = it.value();
    return doc;
}

}  // namespace vh

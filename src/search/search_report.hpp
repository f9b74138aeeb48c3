// The report of a TF search (docs/search.md: the report format); TF table files are in tf/tf_table_file.hpp.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "search/genetic.hpp"
#include "search/goal.hpp"
#include "tf/tf_table_file.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

// Everything a search run reports (docs/search.md: the report format).
struct SearchReport {
    std::string method;  // "ga" or "heuristic"
    std::uint64_t seed = 0;
    nlohmann::json settings = nlohmann::json::object();
    nlohmann::json extra = nlohmann::json::object();  // method options, volume, view, ...
    std::string metric;
    std::vector<double> start, goal, result;
    double start_distance = 0.0, result_distance = 0.0;
    Interval interval;
    std::optional<double> increase_asked, increase_reached;
    std::uint64_t evaluations = 0;
    double wall_seconds = 0.0;
    std::vector<GaGeneration> generations;
};
nlohmann::json to_json(const SearchReport& report);

}  // namespace vh

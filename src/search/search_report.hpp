// Files of the TF search: TF tables (1D or 2D) under a "table" key of the TF JSON, and the search report.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "search/genetic.hpp"
#include "search/goal.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

// Writes a TF JSON readable by read_transfer_function: "opacity" holds control points at the entry centres of
// one row (row 0 of a 1D table, the last = deepest row of a per-slice table), "color" is copied from `colors`,
// and "table" holds the exact table: {"entries": N, "rows": R, "rows_are": "single"|"slice"|"view",
// "alpha": [[row 0], [row 1], ...]} (docs/search.md).
nlohmann::json tf_table_json(const TfTable& table, const TransferFunction& colors);
void write_tf_table_file(const TfTable& table, const TransferFunction& colors, const std::string& path);

// The table of a TF file: its "table" when it has one (entries must equal `entries`), else the control points
// sampled at `entries` entries over [lo, hi]. Throws InputError / UsageError naming the file.
TfTable read_tf_table_file(const std::string& path, int entries, double lo, double hi);
// The same from parsed JSON (nullopt when it has no "table").
std::optional<TfTable> tf_table_from_json(const nlohmann::json& doc, const std::string& what);
// The exact "table" of a JSON TF file, or nullopt when `path` is not such a file (another TF format, FILE#NAME,
// a JSON TF of control points); errors inside a present table are thrown.
std::optional<TfTable> read_tf_table_if_present(const std::string& path);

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

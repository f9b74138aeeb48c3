// Reading and writing the histogram JSON/CSV files that `vishist histogram` produces (docs/formats.md).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/histogram_run.hpp"

namespace vh {

nlohmann::json to_json(const HistogramRun& run);
HistogramRun histogram_run_from_json(const nlohmann::json& json, const std::string& what);
// The "settings" object of a histogram file, read through the settings table (histogram_settings.def): the rows
// the file holds (kFile), or with `file_rows_only` false every row (an API request's settings); other keys are the
// caller's. Each value checked by its row's rule; throws InputError naming `what` and the key.
HistogramSettings histogram_settings_from_json(const nlohmann::json& settings, const std::string& what,
                                               bool file_rows_only = true);

// Writes atomically (temp file then rename) so a failure never leaves half a file.
void write_histogram_json(const HistogramRun& run, const std::string& path);
void write_histogram_csv(const HistogramRun& run, const std::string& path);
// Throws InputError naming the file when it is not a histogram file (missing keys, NaN, negative values).
HistogramRun read_histogram_json(const std::string& path);

}  // namespace vh

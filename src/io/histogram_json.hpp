// Reading and writing the histogram JSON/CSV files that `vishist histogram` produces (docs/formats.md).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/volume.hpp"
#include "render/histogram_types.hpp"

namespace vh {

// Everything a histogram file records beside the views.
struct HistogramRun {
    std::string volume_path;
    std::array<std::int64_t, 3> dims{0, 0, 0};
    std::array<double, 3> spacing{1, 1, 1};
    std::string voxel_type;
    std::pair<double, double> range{0, 0};
    HistogramSettings settings;
    int image_width = 0, image_height = 0, samples_per_ray = 0;
    std::string device;
    std::string tf_source;
    std::vector<ViewHistogram> views;
    nlohmann::json timing_ms = nlohmann::json::object();
};

nlohmann::json to_json(const HistogramRun& run);
HistogramRun histogram_run_from_json(const nlohmann::json& json, const std::string& what);

// Writes atomically (temp file then rename) so a failure never leaves half a file.
void write_histogram_json(const HistogramRun& run, const std::string& path);
void write_histogram_csv(const HistogramRun& run, const std::string& path);
// Throws InputError naming the file when it is not a histogram file (missing keys, NaN, negative values).
HistogramRun read_histogram_json(const std::string& path);

// Writes `text` to `path` (write_output_file: a temporary file and a rename for regular files, symlinks followed,
// FIFOs, devices and "-" written in place); throws InputError on failure.
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace vh

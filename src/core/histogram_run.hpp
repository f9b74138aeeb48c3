// What a histogram file records: the volume, settings, ray grid, device, TF and the per-view histograms.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/histogram_types.hpp"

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
    nlohmann::json plan;  // the plan that ran (render/plan.hpp), written as settings.plan; null: none recorded
    nlohmann::json timing_ms = nlohmann::json::object();
};

}  // namespace vh

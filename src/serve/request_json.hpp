// The studio API's request bodies (docs/studio.md, API): JSON to the public API's values, checked with the checks
// and one-line messages of the CLI and the file readers. Every function throws vh::Error (a 400 answer).
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include <vishist/types.hpp>

namespace vh::serve {

// What names a request in messages ("request: \"settings.bins\" is 0, must be ...").
inline constexpr const char* kRequest = "request";
// The most views one request may ask for.
inline constexpr std::size_t kMaxViews = 4096;
// The largest image side a render or ray_bins request may ask for.
inline constexpr int kMaxImageSide = 4096;

// The body as JSON: an object, else a 400 naming the parse error's byte.
nlohmann::json parse_body(const std::string& body);

// body["tf"]: any JSON TF `--tf` reads (vishist, ParaView, VolView, Slicer .vp.json); absent: the ramp. The TF's
// source (what the histogram file records as settings.tf) is body["tf_name"], default "studio".
vishist::TransferFunction request_tf(const nlohmann::json& body);
// body["views"]: [[yaw, pitch], ...], 1 to kMaxViews finite pairs.
std::vector<vishist::View> request_views(const nlohmann::json& body);
// body[key]: one [yaw, pitch] (default [0, 0]).
vishist::View request_view(const nlohmann::json& body, const std::string& key = "view");
// body["settings"]: any row of the settings table (histogram_settings.def: bins, tf_entries, step, ray_spacing,
// ert, interpolation, range, precision, run_cache), read by the histogram file's reader and checked by the CLI's
// rules. A histogram answer's own keys (image, samples_per_ray, tf) are ignored; any other key is refused.
vishist::HistogramSettings request_settings(const nlohmann::json& body);
// The render settings of body["settings"] (step, tf_entries, interpolation, range, precision as above) and
// body["background"] [r, g, b], body["shading"].
vishist::RenderSettings request_render_settings(const nlohmann::json& body);
// body["size"]: [width, height] in 1..kMaxImageSide (nullopt when absent).
std::optional<std::pair<int, int>> request_size(const nlohmann::json& body);

// Typed members with the checked_number rules (`key` names the member in messages).
double number_member(const nlohmann::json& body, const std::string& key, double fallback, double lo, double hi);
int integer_member(const nlohmann::json& body, const std::string& key, int fallback, int lo, int hi);
std::string string_member(const nlohmann::json& body, const std::string& key, const std::string& fallback);
bool bool_member(const nlohmann::json& body, const std::string& key, bool fallback);
// body[key]: [x0, x1] numbers.
std::pair<double, double> pair_member(const nlohmann::json& body, const std::string& key);

}  // namespace vh::serve

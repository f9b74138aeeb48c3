// What `vishist info` reports about a volume (dims, spacing, type, range, format details, a data histogram), as
// numbers and as its --json document; shared by the CLI and the studio server.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/volume.hpp"

namespace vh {

// Voxel counts in `bins` equal bins over [lo, hi] (the last bin holds hi).
std::vector<std::int64_t> data_histogram(const Volume& volume, double lo, double hi, int bins);
// The format name `info` prints: the reader's, else "raw" for a raw volume, else "unknown".
std::string volume_format_name(const Volume& volume, bool raw);
// The document of `vishist info --json` for the volume read from `path`, its data histogram in `bins` bins.
nlohmann::json volume_info_json(const Volume& volume, const std::string& path, bool raw, int bins);

}  // namespace vh

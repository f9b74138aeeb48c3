// `vishist info`: what a volume file holds (dims, spacing, type, value range, format details, a small data
// histogram), as text or --json; no OpenCL device is needed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "io/volume_info.hpp"

namespace vh::cli {

namespace {

struct InfoOptions {
    VolumeOptions volume;
    int bins = 16;
    bool json = false;
};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

void run_info(const InfoOptions& o) {
    const Volume v = load_volume(o.volume);
    if (o.json) {
        std::cout << volume_info_json(v, o.volume.path, !o.volume.dims.empty(), o.bins).dump(1) << "\n";
        return;
    }
    const auto [lo, hi] = v.min_max();
    const auto counts = data_histogram(v, lo, hi, o.bins);
    const std::string format = volume_format_name(v, !o.volume.dims.empty());
    std::printf("file:    %s\n", o.volume.path.c_str());
    std::printf("format:  %s\n", format.c_str());
    std::printf("dims:    %lld x %lld x %lld (%lld voxels)\n", static_cast<long long>(v.dims[0]),
                static_cast<long long>(v.dims[1]), static_cast<long long>(v.dims[2]),
                static_cast<long long>(v.voxel_count()));
    std::printf("spacing: %s %s %s\n", num(v.spacing[0]).c_str(), num(v.spacing[1]).c_str(), num(v.spacing[2]).c_str());
    std::printf("type:    %s\n", to_string(v.type).c_str());
    std::printf("range:   %s .. %s\n", num(lo).c_str(), num(hi).c_str());
    for (const auto& d : v.details) std::printf("detail:  %s\n", d.c_str());
    const std::int64_t peak = *std::max_element(counts.begin(), counts.end());
    std::printf("histogram (%d bins over the range):\n", o.bins);
    const double width = hi > lo ? (hi - lo) / o.bins : 0.0;
    for (int b = 0; b < o.bins; ++b) {
        const int bar = peak > 0 ? static_cast<int>(std::lround(40.0 * counts[b] / peak)) : 0;
        std::printf("  %12s  %12lld  %s\n", num(lo + b * width).c_str(), static_cast<long long>(counts[b]),
                    std::string(static_cast<std::size_t>(bar), '#').c_str());
    }
}

}  // namespace

void add_info_command(CLI::App& app) {
    auto opts = std::make_shared<InfoOptions>();
    CLI::App* cmd = app.add_subcommand("info", "Print what a volume file holds: dims, spacing, type, range, format "
                                               "details and a small data histogram");
    add_volume_options(*cmd, opts->volume);
    cmd->add_option("--bins", opts->bins, "Bins of the data histogram")->check(CLI::Range(1, 1024))->capture_default_str();
    cmd->add_flag("--json", opts->json, "Print JSON instead of text");
    cmd->callback([opts] { run_info(*opts); });
}

}  // namespace vh::cli

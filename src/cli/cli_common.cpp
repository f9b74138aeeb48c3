// Shared option parsing and loading for the CLI subcommands.
#include "cli/cli_common.hpp"

#include <cmath>
#include <cstdio>
#include <unistd.h>

#include "core/error.hpp"
#include "tf/tf_import.hpp"

namespace vh::cli {

void add_volume_options(CLI::App& cmd, VolumeOptions& o) {
    cmd.add_option("volume", o.path,
                   "Volume file: " + volume_suffixes(", ", "/") +
                       ", a DICOM folder, or raw with --dims/--type (docs/formats-volumes.md)")
        ->required();
    cmd.add_option("--series", o.read.series_uid, "DICOM: Series Instance UID to read from a folder of several series");
    cmd.add_option("--array", o.read.array_name, "VTK: name of the data array to read when there are several");
    cmd.add_option("--volume-index", o.read.volume_index, "4D NIfTI: which volume to read (0-based)")
        ->check(CLI::NonNegativeNumber)->capture_default_str();
    cmd.add_option("--dims", o.dims, "Raw volumes: nx ny nz")->expected(3);
    cmd.add_option("--type", o.type, "Raw volumes: voxel type (uint8, uint16, int16, float32)")->capture_default_str();
    const RawLayout raw_defaults;
    cmd.add_option("--spacing", o.spacing,
                   "Raw volumes: sx sy sz (default " + CLI::detail::to_string(raw_defaults.spacing[0]) + " " +
                       CLI::detail::to_string(raw_defaults.spacing[1]) + " " +
                       CLI::detail::to_string(raw_defaults.spacing[2]) + ")")
        ->expected(3);
    cmd.add_option("--endian", o.endian, "Raw volumes: byte order")->check(CLI::IsMember({"little", "big"}))->capture_default_str();
    cmd.add_option("--byte-skip", o.byte_skip, "Raw volumes: header bytes to skip")->capture_default_str();
}

Volume load_volume(const VolumeOptions& o) {
    std::optional<RawLayout> raw;
    if (!o.dims.empty()) {
        RawLayout layout;
        for (int a = 0; a < 3; ++a) layout.dims[a] = o.dims[a];
        try {
            layout.type = parse_voxel_type(o.type);
        } catch (const UsageError& e) {
            throw UsageError(std::string("--type: ") + e.what());  // say which option holds the bad name
        }
        if (!o.spacing.empty())
            for (int a = 0; a < 3; ++a) layout.spacing[a] = o.spacing[a];
        layout.big_endian = o.endian == "big";
        layout.byte_skip = o.byte_skip;
        raw = layout;
    }
    Volume volume = read_volume(o.path, raw, o.read);
    for (const auto& w : volume.warnings) std::fprintf(stderr, "vishist: warning: %s: %s\n", o.path.c_str(), w.c_str());
    return volume;
}

void add_settings_options(CLI::App& cmd, SettingsOptions& o, const std::map<std::string, std::string>& help) {
    const std::vector<HistogramSetting>& rows = histogram_settings();
    o.values.assign(rows.size(), {});
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const HistogramSetting& row = rows[i];
        if (!row.on_cli()) continue;
        SettingsOptions::Value& v = o.values[i];
        const auto given = help.find(row.name);
        const std::string& text = given == help.end() ? row.help : given->second;
        const SettingRule& rule = row.rule;
        switch (rule.kind) {
            case SettingKind::Integer:
                v.integer = std::get<std::int64_t>(row.default_value);
                cmd.add_option(row.option, v.integer, text)
                    ->check(CLI::Range(static_cast<std::int64_t>(rule.lo), static_cast<std::int64_t>(rule.hi)))
                    ->capture_default_str();
                break;
            case SettingKind::Real:
                v.real = std::get<double>(row.default_value);
                cmd.add_option(row.option, v.real, text)->check(CLI::Range(rule.lo, rule.hi))->capture_default_str();
                break;
            case SettingKind::Choice:
                v.name = std::get<std::string>(row.default_value);
                cmd.add_option(row.option, v.name, text)->check(CLI::IsMember(rule.choices))->capture_default_str();
                break;
            case SettingKind::ValueRange: cmd.add_option(row.option, v.pair, text)->expected(2); break;
            case SettingKind::Flag: cmd.add_flag(row.option, v.flag, text); break;
        }
    }
}

SettingsOptions::Value& SettingsOptions::at(const std::string& setting) {
    const std::vector<HistogramSetting>& rows = histogram_settings();
    values.resize(rows.size());
    return values[static_cast<std::size_t>(&histogram_setting(setting) - rows.data())];
}

HistogramSettings resolve(const SettingsOptions& o) {
    HistogramSettings s;
    const std::vector<HistogramSetting>& rows = histogram_settings();
    for (std::size_t i = 0; i < rows.size() && i < o.values.size(); ++i) {
        const HistogramSetting& row = rows[i];
        if (!row.on_cli()) continue;
        const SettingsOptions::Value& v = o.values[i];
        SettingValue value;
        switch (row.rule.kind) {
            case SettingKind::Integer: value = v.integer; break;
            case SettingKind::Real: value = v.real; break;
            case SettingKind::Choice: value = v.name; break;
            case SettingKind::ValueRange:
                value = v.pair.empty() ? ValueRange{} : ValueRange{std::pair{v.pair[0], v.pair[1]}};
                break;
            case SettingKind::Flag: value = v.flag; break;
        }
        row.check(value);  // before the field narrows it
        row.set(s, value);
    }
    return s;
}

void add_precision_option(CLI::App& cmd, std::string& precision, const std::string& help) {
    cmd.add_option("--precision", precision, help)->check(CLI::IsMember({"double", "float"}))->capture_default_str();
}

KernelConfig kernel_config_for(const ClRuntime& runtime, const HistogramSettings& settings, const std::string& march) {
    KernelConfig config = device_kernel_config(runtime.info().type);
    config.double_accumulation = settings.precision == Precision::Double;
    config.adaptive_march = march == "adaptive";
    return config;
}

void add_march_option(CLI::App& cmd, std::string& march) {
    cmd.add_option("--march", march,
                   "full: march every sample; adaptive: skip the sampling and compositing that cannot change the "
                   "histograms, by a min/max brick grid (same result bit for bit, docs/semantics.md)")
        ->check(CLI::IsMember({"full", "adaptive"}))->capture_default_str();
}

CLI::Validator finite_number() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            double value = 0.0;
            if (!CLI::detail::lexical_cast(text, value)) return "Value " + text + " is not a number";
            return std::isfinite(value) ? std::string() : "Value " + text + " is not a finite number";
        },
        "FINITE");
}

void add_device_option(CLI::App& cmd, std::string& device) {
    cmd.add_option("--device", device, "OpenCL device: a substring of 'platform: name' (see `devices`)");
}

ClRuntime open_runtime(const std::string& device, std::size_t local_slot, const Volume& volume) {
    ClRuntime runtime(device.empty() ? std::nullopt : std::optional<std::string>(device), local_slot);
    const auto volume_bytes = static_cast<std::uint64_t>(volume.voxel_count()) * voxel_size(volume.type);
    runtime.set_build_policy(command_line_build_policy(volume_bytes));  // cached binaries, a child's builds
    std::fprintf(stderr, "vishist: device %s\n", runtime.description().c_str());
    return runtime;
}

TransferFunction load_tf(const std::string& path) {
    if (path.empty()) return ramp_transfer_function();
    ImportedTf imported = import_transfer_function(path);
    for (const auto& w : imported.warnings) std::fprintf(stderr, "vishist: warning: %s: %s\n", path.c_str(), w.c_str());
    return std::move(imported.tf);
}

TransferFunction load_tf(const std::string& path, const Volume& volume) {
    TransferFunction tf = load_tf(path);
    bind_reference_step(tf, volume.spacing);
    return tf;
}

void add_progress_options(CLI::App& cmd, ProgressOptions& o) {
    CLI::Option* on = cmd.add_flag("--progress", o.on,
                                   "Show progress (done/total, time left) on stderr even when it is not a terminal");
    CLI::Option* off = cmd.add_flag("--no-progress", o.off, "Never show progress (default: only on a terminal)");
    on->excludes(off);
}

std::unique_ptr<ProgressReporter> make_progress(const ProgressOptions& o, const std::string& what,
                                                const std::string& items, std::uint64_t units_per_item) {
    if (o.off) return nullptr;
    const bool terminal = ::isatty(2) != 0;
    if (!terminal && !o.on) return nullptr;
    return std::make_unique<ProgressReporter>(stderr, terminal ? ProgressStyle::Terminal : ProgressStyle::Lines, what,
                                              items, units_per_item);
}

}  // namespace vh::cli

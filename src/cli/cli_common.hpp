// Options shared by several subcommands: volume (with raw layout), TF, histogram settings, device.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "io/volume_reader.hpp"
#include "core/histogram_types.hpp"
#include "core/progress.hpp"
#include "tf/transfer_function.hpp"

namespace vh::cli {

struct VolumeOptions {
    std::string path;
    std::vector<std::int64_t> dims;  // raw only
    std::string type = "uint8";
    std::vector<double> spacing;
    std::string endian = "little";
    std::uint64_t byte_skip = 0;
    ReadOptions read;  // --series, --array, --volume-index
};
void add_volume_options(CLI::App& cmd, VolumeOptions& options);
// Reads the volume and prints its warnings to stderr, one line each ("vishist: warning: PATH: ...").
Volume load_volume(const VolumeOptions& options);

// What the options of the histogram settings (core/histogram_settings.hpp, the kCli rows) hold until resolve().
struct SettingsOptions {
    struct Value {
        std::int64_t integer = 0;
        double real = 0.0;
        std::string name;          // a choice
        std::vector<double> pair;  // a value range: LO HI, or empty
        bool flag = false;
    };
    std::vector<Value> values;  // one per row of histogram_settings()
    Value& at(const std::string& setting);  // the value of the row named `setting`
};
// One option per kCli row, in table order, with the row's check, default and help (`help` replaces a row's help
// text for this command, by setting name).
void add_settings_options(CLI::App& cmd, SettingsOptions& options,
                          const std::map<std::string, std::string>& help = {});
HistogramSettings resolve(const SettingsOptions& options);

// Refuses NaN and infinities (CLI11's Range lets NaN through): for angles and other plain numbers.
CLI::Validator finite_number();

// --device: a substring of "platform: name" choosing the OpenCL device.
void add_device_option(CLI::App& cmd, std::string& device);
// The OpenCL runtime on `device` (empty: the default choice); prints which device runs to stderr.
// `local_slot`: an MPI rank's rank on its machine, spreading ranks over the machine's devices (ClRuntime).
// `volume`: the volume the command computes on; its size picks how programs are built (cl/program_build_policy.hpp).
ClRuntime open_runtime(const std::string& device, std::size_t local_slot, const Volume& volume);

// --precision double|float (default double), described by `help`: the render command's (the histogram commands'
// --precision is a histogram setting).
void add_precision_option(CLI::App& cmd, std::string& precision, const std::string& help);
// The kernel configuration suited to the runtime's device, with the accumulation precision `settings` asks for.
// `march` "adaptive" turns the adaptive march on (--march, add_march_option).
KernelConfig kernel_config_for(const ClRuntime& runtime, const HistogramSettings& settings,
                               const std::string& march = "full");
// --march full|adaptive (default full): brick-by-brick marching or every sample (docs/semantics.md, "Adaptive
// marching"); both give the same histograms bit for bit.
void add_march_option(CLI::App& cmd, std::string& march);

// The TF file (or the ramp alpha = x when empty) sampled into a table over the volume's value range.
TransferFunction load_tf(const std::string& path);
// The same for sampling over `volume`: its opacities converted to the volume's reference step when the file gives
// them per a unit distance (Slicer scalarOpacityUnitDistance).
TransferFunction load_tf(const std::string& path, const Volume& volume);

// --progress / --no-progress: the progress line on stderr (docs/reliability.md, "Progress and Ctrl-C"). By default it is drawn when
// stderr is a terminal, rewritten in place; --progress writes it also into a file or pipe, one line per update;
// --no-progress never.
struct ProgressOptions {
    bool on = false, off = false;
};
void add_progress_options(CLI::App& cmd, ProgressOptions& options);
// The reporter the options ask for, or null: "vishist: WHAT: P% (D/T ITEMS), S s left", one item being
// `units_per_item` units of what the work reports (a view is its rays).
std::unique_ptr<ProgressReporter> make_progress(const ProgressOptions& options, const std::string& what,
                                                const std::string& items, std::uint64_t units_per_item = 1);

}  // namespace vh::cli

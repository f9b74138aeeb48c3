// `vishist tf convert`: reads a TF in any format vishist imports and writes it for ParaView, Slicer, Inviwo,
// Voreen or vishist (the targets come from tf_export_formats()).
#include <cstdio>

#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/atomic_file.hpp"
#include "tf/tf_export.hpp"
#include "tf/tf_import.hpp"

namespace vh::cli {

namespace {

struct ConvertOptions {
    std::string input, output, to, name = "vishist";
    std::vector<double> range;
};

void run_convert(const ConvertOptions& o) {
    const TransferFunction tf = load_tf(o.input);
    std::optional<std::pair<double, double>> range;
    if (!o.range.empty()) range = std::make_pair(o.range[0], o.range[1]);
    const std::string text = export_transfer_function(tf, o.to, range, o.name);
    if (tf.opacity_unit_distance > 0.0 && o.to != "vishist")
        std::fprintf(stderr, "vishist: warning: %s: its opacities are per %g world units (scalarOpacityUnitDistance); "
                     "--to %s has no such field, so they are written unchanged\n", o.input.c_str(),
                     tf.opacity_unit_distance, o.to.c_str());
    if (o.output == "-") {
        std::fwrite(text.data(), 1, text.size(), stdout);
        return;
    }
    write_text_atomically(o.output, text);
    std::fprintf(stderr, "vishist: wrote %s (%s)\n", o.output.c_str(), o.to.c_str());
}

}  // namespace

void add_tf_command(CLI::App& app) {
    CLI::App* tf = app.add_subcommand("tf", "Transfer-function files: convert between vishist and other tools");
    tf->require_subcommand(1);
    auto o = std::make_shared<ConvertOptions>();
    std::vector<std::string> names;
    std::string help = "Target format:";
    for (const auto& f : tf_export_formats()) {
        names.emplace_back(f.name);
        help += std::string(" ") + f.name + " = " + f.description + ";";
    }
    CLI::App* convert = tf->add_subcommand("convert", "Convert a TF (any format --tf reads, FILE#NAME for a preset) "
                                                      "to another tool's format (docs/formats.md)");
    convert->add_option("input", o->input, "TF file to read (FILE or FILE#NAME): " + supported_tf_formats())->required();
    convert->add_option("output", o->output, "File to write ('-' for stdout)")->required();
    convert->add_option("--to", o->to, help)->required()->check(CLI::IsMember(names));
    convert->add_option("--range", o->range,
                        "Value range LO HI mapping normalised x to data values (needed between normalised and "
                        "data-space formats)")
        ->expected(2);
    convert->add_option("--name", o->name, "Preset name written into ParaView presets")->capture_default_str();
    convert->callback([o] { run_convert(*o); });
}

}  // namespace vh::cli

// Registration of the CLI subcommands; each lives in its own cmd_*.cpp.
#pragma once
#include <CLI/CLI.hpp>

#include "dist/world.hpp"

namespace vh::cli {

// Each adds one subcommand to `app`; its callback runs the command and throws vh::Error on failure.
void add_devices_command(CLI::App& app);
// histogram, sweep and optimize split their work across the ranks of `world` (docs/scale-out.md); rank 0 writes.
void add_histogram_command(CLI::App& app, const dist::World& world);
void add_distance_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_sweep_command(CLI::App& app, const dist::World& world);
void add_plot_command(CLI::App& app);
void add_goal_command(CLI::App& app);
void add_optimize_command(CLI::App& app, const dist::World& world);
void add_info_command(CLI::App& app);
void add_tf_command(CLI::App& app);
void add_serve_command(CLI::App& app);

}  // namespace vh::cli

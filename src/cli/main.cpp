// vishist's command-line entry point: subcommands, one clear error line and a non-zero exit on failure.
#include <cstdio>
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
    CLI::App app{"vishist: visibility histograms for direct volume rendering, computed with OpenCL"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "vishist 0.1.0");
    vh::cli::add_devices_command(app);
    vh::cli::add_histogram_command(app);
    vh::cli::add_distance_command(app);
    vh::cli::add_render_command(app);
    vh::cli::add_sweep_command(app);
    vh::cli::add_plot_command(app);
    vh::cli::add_goal_command(app);
    vh::cli::add_optimize_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
        std::fprintf(stderr, "vishist: error: %s (see --help)\n", e.what());
        return e.get_exit_code();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vishist: error: %s\n", e.what());
        return 1;
    }
    return 0;
}

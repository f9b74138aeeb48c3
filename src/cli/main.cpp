// vishist's command-line entry point: subcommands, one clear error line and a non-zero exit on failure.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string_view>

#include "cl/program_build_child.hpp"
#include "cl/program_build_policy.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "dist/world.hpp"

int main(int argc, char** argv) {
    // A child that builds one OpenCL program for the command that spawned it (cl/program_build_child.hpp).
    if (argc > 1 && std::string_view(argv[1]) == vh::program_build_child_flag) return vh::run_program_build_child(argc, argv);
    // Under mpirun every rank runs this; an error on any rank ends all of them with its message (dist/world.hpp).
    const vh::dist::World world(argc, argv);
    vh::install_interrupt_handlers();  // Ctrl-C: one line, exit 130, no temporary file left
    CLI::App app{"vishist: visibility histograms for direct volume rendering, computed with OpenCL"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "vishist 0.1.0");
    vh::cli::add_devices_command(app);
    vh::cli::add_histogram_command(app, world);
    vh::cli::add_distance_command(app);
    vh::cli::add_render_command(app);
    vh::cli::add_sweep_command(app, world);
    vh::cli::add_plot_command(app);
    vh::cli::add_goal_command(app);
    vh::cli::add_optimize_command(app, world);
    vh::cli::add_info_command(app);
    vh::cli::add_tf_command(app);
    vh::cli::add_serve_command(app);
    // After the subcommands, which would inherit it: once, in the top-level --help.
    app.footer("Environment:\n  VISHIST_BUILD_CHILD=0|1   build OpenCL programs in this process | always in a child process (unset: "
               "in a child for volumes of " + std::to_string(vh::child_build_min_volume_bytes >> 20) +
               " MiB or more, so the compiler's memory is not the command's)\n"
               "  VISHIST_PROGRAM_CACHE=DIR|off   the program binary cache (unset: $XDG_CACHE_HOME/vishist, else "
               "~/.cache/vishist; docs/formats.md)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {  // --help, --version
            const int status = world.is_root() ? app.exit(e) : 0;
            return world.finish() ? 1 : status;
        }
        if (!world.uses_mpi()) {
            std::fprintf(stderr, "vishist: error: %s (see --help)\n", e.what());
            return e.get_exit_code();
        }
        world.fail(std::string(e.what()) + " (see --help)");
        return e.get_exit_code();
    } catch (const vh::dist::PeerFailed&) {
        return 1;  // the failing rank printed its message
    } catch (const std::exception& e) {
        return world.fail(e.what());
    }
    return world.finish();
}

// `vishist serve`: the studio, a local web page where a TF is edited and its visibility seen live (docs/studio.md).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "api/conversions.hpp"
#include "serve/studio_server.hpp"

namespace vh::cli {

namespace {

struct ServeOptions {
    VolumeOptions volume;
    std::string tf, device;
    int port = 8765;
    bool no_browser = false;
};

// xdg-open URL in a child that leaves at once (the browser is not ours to wait for); nothing when there is none.
void open_browser(const std::string& url) {
    std::string opener;
    if (const char* path = std::getenv("PATH"))
        for (std::string dirs = path; !dirs.empty();) {
            const std::size_t colon = dirs.find(':');
            const std::filesystem::path candidate = std::filesystem::path(dirs.substr(0, colon)) / "xdg-open";
            std::error_code ec;
            if (std::filesystem::exists(candidate, ec)) {
                opener = candidate.string();
                break;
            }
            dirs = colon == std::string::npos ? "" : dirs.substr(colon + 1);
        }
    if (opener.empty()) {
        std::fprintf(stderr, "vishist: no xdg-open here: open the URL above in a browser\n");
        return;
    }
    const pid_t child = ::fork();
    if (child == 0) {
        // A grandchild runs the opener, so nothing is left for us to reap.
        if (::fork() == 0) {
            std::freopen("/dev/null", "w", stdout);
            std::freopen("/dev/null", "w", stderr);
            ::execl(opener.c_str(), "xdg-open", url.c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        ::_exit(0);
    }
    if (child > 0) ::waitpid(child, nullptr, 0);
}

void run_serve(const ServeOptions& o) {
    Volume volume = load_volume(o.volume);
    validate(volume);
    auto impl = std::make_shared<vishist::Volume::Impl>();
    impl->min_max = volume.min_max();
    impl->volume = std::move(volume);
    vishist::Session session(vishist::Volume(impl), o.device.empty() ? std::nullopt : std::optional<std::string>(o.device));
    std::fprintf(stderr, "vishist: device %s\n", session.device().description().c_str());
    serve::StudioOptions options;
    options.volume_path = o.volume.path;
    options.raw = !o.volume.dims.empty();
    options.tf_path = o.tf;
    serve::StudioServer server(session, options);
    server.bind(o.port);
    std::printf("%s\n", server.url().c_str());
    std::fflush(stdout);
    std::fprintf(stderr, "vishist: studio of %s on 127.0.0.1:%d (Ctrl-C stops it)\n", o.volume.path.c_str(), server.port());
    if (!o.no_browser) open_browser(server.url());
    server.run();
}

}  // namespace

void add_serve_command(CLI::App& app) {
    auto o = std::make_shared<ServeOptions>();
    CLI::App* cmd = app.add_subcommand("serve", "The studio: edit a TF in the browser and see its visibility "
                                                "histogram and rendering live (127.0.0.1 only; docs/studio.md)");
    add_volume_options(*cmd, o->volume);
    cmd->add_option("--tf", o->tf, "Starting TF (any format --tf reads; default the ramp alpha = x)");
    cmd->add_option("--port", o->port, "Port on 127.0.0.1 (0: a free one)")->check(CLI::Range(0, 65535))->capture_default_str();
    cmd->add_flag("--no-browser", o->no_browser, "Only print the URL (default: also open it with xdg-open)");
    add_device_option(*cmd, o->device);
    cmd->callback([o] { run_serve(*o); });
}

}  // namespace vh::cli

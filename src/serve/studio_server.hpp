// `vishist serve`: the studio's HTTP server on 127.0.0.1 (docs/studio.md). One Session (the device volume and its
// run caches) per server, device work on one worker thread, every request gated by the per-run token and the Host
// check, the page served from the binary.
#pragma once
#include <cstddef>
#include <memory>
#include <string>

#include <vishist/session.hpp>

#include "core/volume.hpp"

namespace vh::serve {

struct StudioOptions {
    std::string volume_path;       // as given on the command line: what histogram files and commands name
    bool raw = false;              // the volume was read as raw (--dims): `info` says "raw"
    std::string tf_path;           // --tf, "" for the ramp
    std::size_t max_body_bytes = std::size_t{8} << 20;  // larger request bodies get 413
    int threads = 16;              // request threads (a waiting histogram or an event stream holds one)
};

class StudioServer {
public:
    // Reads options.tf_path (any format --tf reads) and draws a fresh token. Throws vh::Error.
    StudioServer(vishist::Session& session, StudioOptions options);
    ~StudioServer();
    StudioServer(const StudioServer&) = delete;
    StudioServer& operator=(const StudioServer&) = delete;

    // Binds 127.0.0.1:port (0: a free port) and returns the port; throws vh::Error naming the port.
    int bind(int port);
    // Serves until stop() (from another thread); the worker finishes its job, waiting jobs are dropped.
    void run();
    void stop();
    // Blocks until run() accepts connections (tests).
    void wait_until_ready() const;

    const std::string& token() const;
    int port() const;
    // http://127.0.0.1:PORT/?token=TOKEN
    std::string url() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace vh::serve

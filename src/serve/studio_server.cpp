// The studio's HTTP server (see studio_server.hpp): the gate, the page, and the API of docs/studio.md.
#include "serve/studio_server.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/conversions.hpp"
#include "core/checked_number.hpp"
#include "core/error.hpp"
#include "image/image.hpp"
#include "image/oiio_codec.hpp"
#include "image/ring_figure.hpp"
#include "io/histogram_json.hpp"
#include "io/volume_info.hpp"
#include "search/goal.hpp"
#include "serve/device_worker.hpp"
#include "serve/ray_bins.hpp"
#include "serve/request_json.hpp"
#include "serve/security.hpp"
#include "serve/web_assets.hpp"
#include "tf/tf_export.hpp"
#include "tf/tf_import.hpp"
#include "tf/transfer_function.hpp"

namespace vh::serve {

using nlohmann::json;

namespace {

// A request the server refuses with its status and one line (the CLI's message where there is one).
struct Refusal {
    int status;
    std::string message;
};

void send_json(httplib::Response& res, int status, const json& doc) {
    res.status = status;
    res.set_content(doc.dump(1) + "\n", "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
    send_json(res, status, json{{"error", message}});
}

// The body of a POST, or the "q" parameter of a GET (the same JSON, URL-encoded, for <img src=...>).
json request_body(const httplib::Request& req) {
    if (req.method == "GET") return req.has_param("q") ? parse_body(req.get_param_value("q")) : json::object();
    return parse_body(req.body);
}

// 8-bit RGB PNG bytes, exactly as `vishist render -o` writes them.
std::string png_bytes(const RgbImage& image) {
    const std::vector<unsigned char> rgb8 = image.to_8bit();
    std::vector<unsigned char> encoded;
    std::string error;
    if (oiio::encode_png(rgb8.data(), image.width(), image.height(), encoded, error) != oiio::PngStatus::Ok)
        throw Error("cannot encode PNG: " + error);
    return std::string(reinterpret_cast<const char*>(encoded.data()), encoded.size());
}

RgbImage rgb_of(const vishist::Image& image) {
    RgbImage out(image.width, image.height);
    for (std::size_t p = 0; p < static_cast<std::size_t>(image.width) * image.height; ++p)
        for (int c = 0; c < 3; ++c) out.data()[3 * p + c] = image.rgba[4 * p + c];
    return out;
}

// The histogram file of `vishist histogram --json` for `r`, its timing the server's compute time.
std::string histogram_document(const vishist::HistogramResult& r) {
    json doc = json::parse(r.to_json());
    doc["timing_ms"] = {{"compute", r.compute_ms}};
    return doc.dump(1) + "\n";
}

json tf_json(const vishist::TransferFunction& tf) {
    return json::parse(export_transfer_function(vishist::detail::to_internal(tf), "vishist", std::nullopt, "vishist"));
}

// One search's events, read by its event streams (server-sent events).
struct Search {
    std::uint64_t id = 0;
    std::mutex mutex;
    std::condition_variable changed;
    std::vector<std::string> events;  // "event: NAME\ndata: JSON\n\n"
    bool finished = false;
    std::atomic<bool> cancel{false};

    void push(const std::string& name, const json& data, bool last = false) {
        {
            std::lock_guard lock(mutex);
            events.push_back("event: " + name + "\ndata: " + data.dump() + "\n\n");
            finished = finished || last;
        }
        changed.notify_all();
    }
};

}  // namespace

struct StudioServer::Impl {
    vishist::Session& session;
    StudioOptions options;
    const vh::Volume& host;  // the session's host volume (read-only: linked views and info read it on any thread)
    std::string token = random_token();
    std::string nonce = random_token();
    int port = 0;
    vishist::TransferFunction initial_tf;
    httplib::Server server;
    DeviceWorker worker;
    std::atomic<bool> stopping{false};

    std::mutex searches_mutex;
    std::map<std::uint64_t, std::shared_ptr<Search>> searches;
    std::uint64_t next_search = 1;
    std::shared_ptr<Search> running_search;

    std::mutex info_mutex;
    std::map<int, std::string> info_cache;  // `info --json` per bin count

    Impl(vishist::Session& s, StudioOptions o)
        : session(s), options(std::move(o)), host(session.volume().impl()->volume) {
        if (options.tf_path.empty()) {
            initial_tf = vishist::TransferFunction::ramp();
        } else {
            ImportedTf imported = import_transfer_function(options.tf_path);
            for (const auto& w : imported.warnings)
                std::fprintf(stderr, "vishist: warning: %s: %s\n", options.tf_path.c_str(), w.c_str());
            initial_tf = vishist::detail::from_internal(normalised_for_editor(imported.tf, std::nullopt, imported.warnings));
        }
        install_gate();
        install_page();
        install_api();
    }

    // The value range a TF is sampled over: the settings' range, else the volume's (scanned once).
    std::pair<double, double> range_of(const std::optional<std::pair<double, double>>& range) const {
        return range ? *range : session.volume().min_max();
    }

    // A TF as the editor holds it: normalised x, opacities per the reference step (a Slicer unit distance is
    // converted point by point, with a warning).
    TransferFunction normalised_for_editor(TransferFunction tf, const std::optional<std::pair<double, double>>& range,
                                           std::vector<std::string>& warnings) const {
        if (tf.data_space) {
            const auto [lo, hi] = range_of(range);
            const auto map = [lo = lo, hi = hi](double x) { return hi > lo ? std::clamp((x - lo) / (hi - lo), 0.0, 1.0) : 0.0; };
            for (auto& p : tf.opacity) p.x = map(p.x);
            for (auto& p : tf.color) p.x = map(p.x);
            tf.data_space = false;
            warnings.push_back("data values mapped to [0, 1] over the range " + std::to_string(lo) + " .. " +
                               std::to_string(hi));
        }
        if (tf.opacity_unit_distance > 0.0) {
            const double reference = std::min({host.spacing[0], host.spacing[1], host.spacing[2]});
            for (auto& p : tf.opacity) p.alpha = opacity_for_reference_step(p.alpha, tf.opacity_unit_distance, reference);
            warnings.push_back("opacities per " + std::to_string(tf.opacity_unit_distance) +
                               " world units converted to the reference step at the control points (`--tf FILE` "
                               "converts each table entry, so the two differ between points)");
            tf.opacity_unit_distance = 0.0;
        }
        return tf;
    }

    // Runs `f` and answers its errors: bad input 400 with the one line, anything else 500.
    template <typename F>
    void answer(httplib::Response& res, F&& f) {
        try {
            f();
        } catch (const Refusal& r) {
            send_error(res, r.status, r.message);
        } catch (const vishist::Error& e) {
            send_error(res, 400, e.what());
        } catch (const vh::Error& e) {
            send_error(res, 400, e.what());
        } catch (const json::exception&) {
            send_error(res, 400, "request: a value has the wrong kind (docs/studio.md)");
        } catch (const std::bad_alloc&) {
            send_error(res, 500, "out of memory");
        } catch (const std::exception& e) {
            send_error(res, 500, std::string("internal error: ") + e.what());
        }
    }

    // The latest-wins slot of `what` for the client that sent `req`: a page sends X-Vishist-Client (one id per
    // tab), so one tab's edit never supersedes another's; without it each connection is a client of its own.
    static std::string slot(const std::string& what, const httplib::Request& req) {
        const std::string client = req.get_header_value("X-Vishist-Client");
        if (!client.empty() && client.size() <= 64) return what + ":" + client;
        return what + ":" + req.remote_addr + ":" + std::to_string(req.remote_port);
    }

    void superseded(httplib::Response& res, const std::string& what) {
        send_json(res, 409, json{{"status", "superseded"},
                                 {"error", what + " request superseded by a newer one (the latest edit wins)"}});
    }

    // Every request: the Host header, the Origin of a browser's request, then the token (query or header).
    void install_gate() {
        server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
            res.set_header("X-Content-Type-Options", "nosniff");
            res.set_header("Referrer-Policy", "no-referrer");
            res.set_header("Cache-Control", "no-store");
            res.set_header("X-Frame-Options", "DENY");
            const std::string host = req.get_header_value("Host");
            if (!allowed_host(host, port)) {
                send_error(res, 403, "Host '" + host + "' is not this server (127.0.0.1:" + std::to_string(port) +
                                         " or localhost:" + std::to_string(port) + "): refused against DNS rebinding");
                return httplib::Server::HandlerResponse::Handled;
            }
            if (req.has_header("Origin") && !allowed_origin(req.get_header_value("Origin"), port)) {
                send_error(res, 403, "Origin '" + req.get_header_value("Origin") + "' is not this server: refused");
                return httplib::Server::HandlerResponse::Handled;
            }
            std::string given;
            if (req.has_header("X-Vishist-Token")) given = req.get_header_value("X-Vishist-Token");
            else if (req.has_param("token")) given = req.get_param_value("token");
            else {
                send_error(res, 401, "this server needs its token: open the URL `vishist serve` printed "
                                     "(?token=...) or send the header X-Vishist-Token");
                return httplib::Server::HandlerResponse::Handled;
            }
            if (!tokens_equal(given, token)) {
                send_error(res, 403, "wrong token (each `vishist serve` run draws a new one: use the URL it printed)");
                return httplib::Server::HandlerResponse::Handled;
            }
            return httplib::Server::HandlerResponse::Unhandled;
        });
        server.set_error_handler([this](const httplib::Request&, httplib::Response& res) {
            if (!res.body.empty()) return;
            if (res.status == 413)
                send_error(res, 413, "request body larger than " + std::to_string(options.max_body_bytes) + " bytes");
            else if (res.status == 404)
                send_error(res, 404, "no such page or API (docs/studio.md lists the API)");
            else
                send_error(res, res.status, "HTTP " + std::to_string(res.status));
        });
        server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
            try {
                std::rethrow_exception(ep);
            } catch (const std::exception& e) {
                send_error(res, 500, std::string("internal error: ") + e.what());
            } catch (...) {
                send_error(res, 500, "internal error");
            }
        });
        server.set_payload_max_length(options.max_body_bytes);
        server.set_keep_alive_timeout(2);
        server.set_tcp_nodelay(true);  // small answers go out at once (no Nagle wait for the client's delayed ACK)
        server.new_task_queue = [threads = options.threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
    }

    // The embedded page: "/" is index.html for this run; any other path is an embedded file or 404.
    void install_page() {
        server.Get("/", [this](const httplib::Request&, httplib::Response& res) {
            res.set_header("Content-Security-Policy", content_security_policy(nonce));
            res.set_content(studio_index_html(token, nonce), "text/html; charset=utf-8");
        });
        server.Get(R"(/(?!api/).*)", [this](const httplib::Request& req, httplib::Response& res) {
            const std::optional<WebAsset> asset = web_asset(req.path);
            if (!asset || req.path == "/index.html") {
                send_error(res, 404, "no such page: " + req.path);
                return;
            }
            res.set_content(*asset->content, asset->mime.c_str());
        });
    }

    json state() const {
        json export_formats = json::array();
        for (const TfExportFormat& f : tf_export_formats())
            export_formats.push_back({{"name", f.name}, {"description", f.description}, {"data_space", f.data_space}});
        const vishist::HistogramSettings defaults;
        const auto [lo, hi] = session.volume().min_max();
        return {{"version", "vishist 0.1.0"},
                {"volume", {{"path", options.volume_path}, {"dims", host.dims}, {"spacing", host.spacing},
                            {"type", to_string(host.type)}, {"range", {lo, hi}}}},
                {"device", session.device().description()},
                {"tf", tf_json(initial_tf)},
                {"tf_name", options.tf_path.empty() ? std::string("ramp") : options.tf_path},
                {"settings", {{"bins", defaults.bins}, {"tf_entries", defaults.tf_entries}, {"step", defaults.step},
                              {"ray_spacing", defaults.ray_spacing}, {"ert", defaults.ert},
                              {"interpolation", defaults.interpolation}, {"precision", "double"},
                              {"run_cache", false}}},
                {"interpolations", interpolation_names()},
                {"export_formats", export_formats},
                {"limits", {{"max_body_bytes", options.max_body_bytes}, {"max_views", kMaxViews},
                            {"max_image_side", kMaxImageSide}}}};
    }

    std::string info(int bins) {
        std::lock_guard lock(info_mutex);
        auto it = info_cache.find(bins);
        if (it == info_cache.end())
            it = info_cache.emplace(bins, volume_info_json(host, options.volume_path, options.raw, bins).dump(1) + "\n").first;
        return it->second;
    }

    // The engine's inputs for the CPU passes: the TF's table over the settings' range (the range made explicit, so
    // the pass does not scan the volume again).
    std::pair<TfTable, HistogramSettings> cpu_inputs(const vishist::TransferFunction& tf,
                                                     const vishist::HistogramSettings& settings) const {
        HistogramSettings internal = vishist::detail::to_internal(settings);
        internal.range = range_of(settings.range);
        TfTable table = sample_table(vishist::detail::to_internal(tf), internal.tf_entries, internal.range->first,
                                     internal.range->second);
        return {std::move(table), internal};
    }

    void install_api() {
        auto route = [this](const char* pattern, bool get, bool post, auto handler) {
            auto wrapped = [this, handler](const httplib::Request& req, httplib::Response& res) {
                answer(res, [&] { handler(req, res); });
            };
            if (get) server.Get(pattern, wrapped);
            if (post) server.Post(pattern, wrapped);
        };
        route("/api/state", true, false, [this](const httplib::Request&, httplib::Response& res) {
            send_json(res, 200, state());
        });
        route("/api/info", true, false, [this](const httplib::Request& req, httplib::Response& res) {
            json q = json::object();
            if (req.has_param("bins")) q["bins"] = json::parse(req.get_param_value("bins"), nullptr, false);
            res.set_content(info(integer_member(q, "bins", 16, 1, 1024)), "application/json");
        });
        route("/api/histogram", false, true, [this](const httplib::Request& req, httplib::Response& res) {
            histogram(request_body(req), slot("histogram", req), res);
        });
        route("/api/render", true, true, [this](const httplib::Request& req, httplib::Response& res) {
            render(request_body(req), slot("render", req), res);
        });
        route("/api/ring", true, true, [this](const httplib::Request& req, httplib::Response& res) {
            ring(request_body(req), slot("ring", req), res);
        });
        route("/api/ray_bins", false, true, [this](const httplib::Request& req, httplib::Response& res) {
            ray_bins_image(request_body(req), slot("ray_bins", req), res);
        });
        route("/api/ray", false, true, [this](const httplib::Request& req, httplib::Response& res) {
            ray(request_body(req), res);
        });
        route("/api/goal", true, true, [this](const httplib::Request& req, httplib::Response& res) {
            goal(request_body(req), res);
        });
        route("/api/tf/import", false, true, [this](const httplib::Request& req, httplib::Response& res) {
            tf_import(request_body(req), res);
        });
        route("/api/tf/export", false, true, [this](const httplib::Request& req, httplib::Response& res) {
            tf_export(request_body(req), res);
        });
        route("/api/optimize", false, true, [this](const httplib::Request& req, httplib::Response& res) {
            optimize(request_body(req), res);
        });
        route("/api/optimize/cancel", false, true, [this](const httplib::Request& req, httplib::Response& res) {
            const json body = request_body(req);
            const std::shared_ptr<Search> search = find_search(body);
            search->cancel = true;
            send_json(res, 200, json{{"job", search->id}, {"cancel", true}});
        });
        server.Get("/api/optimize/events", [this](const httplib::Request& req, httplib::Response& res) {
            answer(res, [&] { search_events(req, res); });
        });
    }

    void histogram(const json& body, const std::string& slot, httplib::Response& res) {
        const vishist::TransferFunction tf = request_tf(body);
        const std::vector<vishist::View> views = request_views(body);
        const vishist::HistogramSettings settings = request_settings(body);
        std::string document, cache = "off";
        double compute_ms = 0.0;
        const bool ran = worker.run(slot, [&] {
            const std::size_t before = session.cached_views();
            const vishist::HistogramResult r = session.histogram(tf, views, settings);
            if (settings.run_cache && settings.precision == vishist::Precision::Double && settings.ert == 0.0)
                cache = session.cached_views() > before ? "built" : "hit";
            compute_ms = r.compute_ms;
            document = histogram_document(r);
        });
        if (!ran) return superseded(res, "histogram");
        res.set_header("X-Vishist-Run-Cache", cache);
        res.set_header("X-Vishist-Compute-Ms", std::to_string(compute_ms));
        res.set_content(document, "application/json");
    }

    void render(const json& body, const std::string& slot, httplib::Response& res) {
        const vishist::TransferFunction tf = request_tf(body);
        const vishist::View view = request_view(body);
        const auto size = request_size(body);
        const vishist::RenderSettings settings = request_render_settings(body);
        std::string png;
        const auto t0 = std::chrono::steady_clock::now();
        const bool ran = worker.run(slot, [&] {
            png = png_bytes(rgb_of(session.render(tf, view, size, settings)));
        });
        if (!ran) return superseded(res, "render");
        res.set_header("X-Vishist-Compute-Ms",
                       std::to_string(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()));
        res.set_content(png, "image/png");
    }

    void ring(const json& body, const std::string& slot, httplib::Response& res) {
        const vishist::TransferFunction tf = request_tf(body);
        vishist::HistogramSettings settings = request_settings(body);
        const int views = integer_member(body, "views", 36, 1, 720);
        const double pitch = number_member(body, "pitch", 0.0, -1e9, 1e9);
        const double yaw = number_member(body, "yaw", 0.0, -1e9, 1e9);
        RingFigureOptions figure;
        figure.size = integer_member(body, "figure_size", 800, 200, 4000);
        figure.scale = bool_member(body, "linear", false) ? VisibilityScale::Linear : VisibilityScale::Log;
        figure.dataset = std::filesystem::path(options.volume_path).filename().string();
        figure.tf_name = std::filesystem::path(tf.source).filename().string();
        std::string png;
        const bool ran = worker.run(slot, [&] {
            const vishist::HistogramResult r = session.histogram(tf, vishist::view_sweep(views, pitch), settings);
            const HistogramRun run = histogram_run_from_json(json::parse(r.to_json()), "ring");
            const RingLayout layout = make_ring_layout(figure, run);
            vishist::RenderSettings render;
            render.step = settings.step;
            render.tf_entries = settings.tf_entries;
            render.interpolation = settings.interpolation;
            render.range = run.range;
            render.background = {0.08, 0.08, 0.09};  // the sweep figure's (vishist sweep --background)
            render.precision = settings.precision;
            const int side = layout.center_image_side();
            const RgbImage center = rgb_of(session.render(tf, {yaw, pitch}, std::make_pair(side, side), render));
            png = png_bytes(draw_ring_figure(run, center, figure));
        });
        if (!ran) return superseded(res, "ring");
        res.set_content(png, "image/png");
    }

    void ray_bins_image(const json& body, const std::string& slot, httplib::Response& res) {
        const vishist::TransferFunction tf = request_tf(body);
        const vishist::View view = request_view(body);
        const vishist::HistogramSettings settings = request_settings(body);
        const auto size = request_size(body);
        if (size && static_cast<long long>(size->first) * size->second * settings.bins > (1LL << 25))
            throw UsageError("ray_bins: width x height x bins must stay under 2^25 values");
        RayBins bins;
        const bool ran = worker.run(slot, [&] {
            const auto [table, internal] = cpu_inputs(tf, settings);
            bins = serve::ray_bins(host, table, internal, {view.yaw, view.pitch}, size);
        });
        if (!ran) return superseded(res, "ray_bins");
        std::string bytes(bins.visibility.size() * sizeof(float), '\0');
        for (std::size_t i = 0; i < bins.visibility.size(); ++i) {
            const float v = static_cast<float>(bins.visibility[i]);
            std::memcpy(bytes.data() + i * sizeof(float), &v, sizeof(float));
        }
        res.set_header("X-Vishist-Width", std::to_string(bins.width));
        res.set_header("X-Vishist-Height", std::to_string(bins.height));
        res.set_header("X-Vishist-Bins", std::to_string(bins.bins));
        res.set_content(bytes, "application/octet-stream");
    }

    void ray(const json& body, httplib::Response& res) {
        const vishist::TransferFunction tf = request_tf(body);
        const vishist::View view = request_view(body);
        const vishist::HistogramSettings settings = request_settings(body);
        const auto size = request_size(body);
        if (!body.contains("pixel")) throw InputError(kRequest, "has no \"pixel\" [x, y]");
        const json& p = body.at("pixel");
        if (!p.is_array() || p.size() != 2) throw InputError(kRequest, "\"pixel\" must be [x, y]");
        const int x = integer_member(json{{"pixel[0]", p[0]}}, "pixel[0]", 0, 0, kMaxImageSide * 64);
        const int y = integer_member(json{{"pixel[1]", p[1]}}, "pixel[1]", 0, 0, kMaxImageSide * 64);
        const auto [table, internal] = cpu_inputs(tf, settings);
        const std::vector<RaySample> samples = ray_samples(host, table, internal, {view.yaw, view.pitch}, size, x, y);
        json list = json::array();
        std::vector<double> per_bin(static_cast<std::size_t>(settings.bins), 0.0);
        for (const RaySample& s : samples) {
            list.push_back({s.k, s.value, s.bin, s.alpha, s.transmittance, s.visibility});
            per_bin[static_cast<std::size_t>(s.bin)] += s.visibility;
        }
        send_json(res, 200, json{{"pixel", {x, y}}, {"columns", {"k", "value", "bin", "alpha", "T", "visibility"}},
                                 {"samples", list}, {"visibility_sum", per_bin}});
    }

    // The goal file `vishist goal HISTOGRAM --interval X0 X1 --scale F` (or --add D) writes, from a histogram
    // answer of this API.
    void goal(const json& body, httplib::Response& res) {
        if (!body.contains("histogram")) throw InputError(kRequest, "has no \"histogram\" (a /api/histogram answer)");
        const HistogramRun run = histogram_run_from_json(body.at("histogram"), "request histogram");
        if (run.views.empty()) throw InputError("request histogram", "holds no views");
        const bool has_scale = body.contains("scale"), has_add = body.contains("add");
        if (has_scale == has_add) throw UsageError("goal: give exactly one of --scale F and --add D");
        GoalAmount amount = has_scale ? GoalAmount{GoalKind::Scale, number_member(body, "scale", 1.0, -1e300, 1e300), {}}
                                      : GoalAmount{GoalKind::Add, number_member(body, "add", 0.0, -1e300, 1e300), {}};
        validate(amount);
        if (!body.contains("interval")) throw UsageError("goal: --scale and --add need --interval X0 X1");
        const auto [x0, x1] = pair_member(body, "interval");
        const Interval interval{x0, x1};
        validate(interval);
        const int views = static_cast<int>(run.views.size());
        const bool all_views = bool_member(body, "all_views", false);
        const int view = integer_member(body, "view", 0, 0, views - 1);
        std::vector<std::size_t> picked;
        for (int v = all_views ? 0 : view; v < (all_views ? views : view + 1); ++v) picked.push_back(static_cast<std::size_t>(v));
        const GoalFile g = make_goal_file(run, picked, interval, amount, string_member(body, "source", "studio"));
        send_json(res, 200, to_json(g));
    }

    // Any TF file `--tf` reads, as the editor's vishist JSON (normalised x).
    void tf_import(const json& body, httplib::Response& res) {
        if (!body.contains("text") || !body.at("text").is_string())
            throw InputError(kRequest, "has no \"text\" (the TF file's content)");
        const std::string name = string_member(body, "name", "upload");
        ImportedTf imported =
            import_transfer_function_text(body.at("text").get<std::string>(), name, string_member(body, "preset", ""));
        std::optional<std::pair<double, double>> range;
        if (body.contains("range")) range = pair_member(body, "range");
        const TransferFunction tf = normalised_for_editor(imported.tf, range, imported.warnings);
        send_json(res, 200, json{{"tf", json::parse(export_transfer_function(tf, "vishist", std::nullopt, name))},
                                 {"format", imported.format}, {"warnings", imported.warnings}});
    }

    // The text `vishist tf convert TF OUT --to FORMAT [--range LO HI] [--name NAME]` writes.
    void tf_export(const json& body, httplib::Response& res) {
        const vishist::TransferFunction tf = request_tf(body);
        const std::string to = string_member(body, "to", "vishist");
        std::optional<std::pair<double, double>> range;
        if (body.contains("range")) range = pair_member(body, "range");
        else if (!tf.data_space) range = session.volume().min_max();  // Slicer holds data values
        const std::string text = export_transfer_function(vishist::detail::to_internal(tf), to, range,
                                                          string_member(body, "name", "vishist"));
        res.set_content(text, to == "vishist" || to == "paraview" ? "application/json" : "text/plain; charset=utf-8");
    }

    std::shared_ptr<Search> find_search(const json& body) {
        const int id = integer_member(body, "job", 0, 1, std::numeric_limits<int>::max());
        std::lock_guard lock(searches_mutex);
        const auto it = searches.find(static_cast<std::uint64_t>(id));
        if (it == searches.end()) throw Refusal{404, "no search job " + std::to_string(id)};
        return it->second;
    }

    void optimize(const json& body, httplib::Response& res) {
        vishist::OptimizeRequest q;
        q.start = request_tf(body);
        q.view = request_view(body);
        q.settings = request_settings(body);
        q.settings.run_cache = false;
        q.method = string_member(body, "method", "gradient");
        if (q.method != "gradient" && q.method != "ga" && q.method != "heuristic")
            throw UsageError("--method must be ga, heuristic or gradient, not '" + q.method + "'");
        q.metric = string_member(body, "metric", "emd-hat");
        DistanceOptions metric;
        parse_metric(q.metric, metric);
        if (body.contains("goal")) {
            std::vector<double> g;
            for (const json& v : body.at("goal")) g.push_back(checked_double(v, kRequest, "goal[]", 0.0, 1e300));
            q.goal = g;
        }
        if (body.contains("interval")) {
            const auto [x0, x1] = pair_member(body, "interval");
            q.interval = {x0, x1};
        } else {
            throw UsageError("give --interval X0 X1 with --scale F (or --add D)");
        }
        if (body.contains("scale")) q.scale = number_member(body, "scale", 1.0, 0.0, 1e300);
        if (body.contains("add")) q.add = number_member(body, "add", 0.0, -1e300, 1e300);
        q.seed = static_cast<std::uint64_t>(integer_member(body, "seed", 1, 0, std::numeric_limits<int>::max()));
        q.population = integer_member(body, "population", q.population, 2, 100000);
        q.generations = integer_member(body, "generations", q.generations, 1, 100000);
        if (body.contains("factor")) q.factor = number_member(body, "factor", 1.0, 0.0, 1e300);
        std::shared_ptr<Search> search = std::make_shared<Search>();
        {
            std::lock_guard lock(searches_mutex);
            if (running_search && !running_search->finished)
                throw Refusal{409, "a search is running (job " + std::to_string(running_search->id) + "): cancel it first"};
            search->id = next_search++;
            searches[search->id] = search;
            running_search = search;
            while (searches.size() > 16) searches.erase(searches.begin());  // keep the recent ones' results
        }
        worker.post([this, search, q] { run_search(*search, q); },
                    [search] { search->push("cancelled", json{{"reason", "the server stopped"}}, true); });
        send_json(res, 202, json{{"job", search->id}});
    }

    void run_search(Search& search, const vishist::OptimizeRequest& q) {
        try {
            using Clock = std::chrono::steady_clock;
            auto last = Clock::now() - std::chrono::seconds(1);
            const vishist::OptimizeResult r = session.optimize(q, [&](std::uint64_t done, std::uint64_t total) {
                if (Clock::now() - last > std::chrono::milliseconds(50) || done >= total) {
                    last = Clock::now();
                    search.push("progress", json{{"done", done}, {"total", total}});
                }
                return !search.cancel.load() && !stopping.load();
            });
            vishist::TransferFunction tf;
            if (r.tf) {
                tf = *r.tf;
            } else {
                // A table method's result: the control points at the entry centres of its (deepest) row.
                const int row = r.rows - 1;
                for (int i = 0; i < r.entries; ++i)
                    tf.opacity.push_back({(i + 0.5) / r.entries, r.table[static_cast<std::size_t>(row) * r.entries + i]});
                tf.color = q.start.color;
                tf.data_space = false;
            }
            tf.source = "optimize --method " + q.method;
            auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
            search.push("result",
                        json{{"tf", tf_json(tf)}, {"report", json::parse(r.report_json)}, {"rows", r.rows},
                             {"rows_are", r.rows_are}, {"start_distance", r.start_distance},
                             {"result_distance", r.result_distance}, {"increase_asked", optional(r.increase_asked)},
                             {"increase_reached", optional(r.increase_reached)}, {"evaluations", r.evaluations},
                             {"wall_seconds", r.wall_seconds}, {"start_histogram", r.start_histogram},
                             {"goal", r.goal}, {"result_histogram", r.result_histogram}},
                        true);
        } catch (const vishist::Cancelled&) {
            search.push("cancelled", json{{"reason", stopping ? "the server stopped" : "cancelled"}}, true);
        } catch (const std::exception& e) {
            search.push("error", json{{"error", e.what()}}, true);
        }
    }

    // The search's events as server-sent events, from the first (a late reader gets them all), until it ends.
    void search_events(const httplib::Request& req, httplib::Response& res) {
        json q = json::object();
        if (req.has_param("job")) q["job"] = json::parse(req.get_param_value("job"), nullptr, false);
        const std::shared_ptr<Search> search = find_search(q);
        res.set_header("X-Accel-Buffering", "no");
        res.set_chunked_content_provider("text/event-stream", [this, search, next = std::size_t{0}](
                                                                  std::size_t, httplib::DataSink& sink) mutable {
            std::vector<std::string> fresh;
            bool finished = false;
            {
                std::unique_lock lock(search->mutex);
                search->changed.wait_for(lock, std::chrono::milliseconds(500),
                                         [&] { return search->events.size() > next || search->finished; });
                fresh.assign(search->events.begin() + static_cast<std::ptrdiff_t>(next), search->events.end());
                next = search->events.size();
                finished = search->finished;
            }
            if (fresh.empty() && !finished) fresh.push_back(": waiting\n\n");  // a comment: keeps the stream alive
            for (const std::string& e : fresh)
                if (!sink.write(e.data(), e.size())) return false;
            if (finished || stopping) sink.done();
            return true;
        });
    }
};

StudioServer::StudioServer(vishist::Session& session, StudioOptions options)
    : impl_(std::make_unique<Impl>(session, std::move(options))) {}

StudioServer::~StudioServer() { stop(); }

int StudioServer::bind(int port) {
    if (port < 0 || port > 65535) throw UsageError("--port must be in 0..65535, got " + std::to_string(port));
    const int bound = port == 0 ? impl_->server.bind_to_any_port("127.0.0.1")
                                : (impl_->server.bind_to_port("127.0.0.1", port) ? port : -1);
    if (bound <= 0)
        throw Error("cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno) +
                    " (is another server on that port? --port 0 picks a free one)");
    impl_->port = bound;
    return bound;
}

void StudioServer::run() {
    if (impl_->port == 0) throw Error("serve: bind() before run()");
    impl_->server.listen_after_bind();
}

void StudioServer::stop() {
    impl_->stopping = true;
    {
        std::lock_guard lock(impl_->searches_mutex);
        for (auto& [id, search] : impl_->searches) search->changed.notify_all();
    }
    impl_->server.stop();
    impl_->worker.stop();
}

void StudioServer::wait_until_ready() const {
    while (!impl_->server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

const std::string& StudioServer::token() const { return impl_->token; }
int StudioServer::port() const { return impl_->port; }
std::string StudioServer::url() const {
    return "http://127.0.0.1:" + std::to_string(impl_->port) + "/?token=" + impl_->token;
}

}  // namespace vh::serve

// The studio server from outside, on loopback only: the token, the Host and Origin checks, limits, bad input,
// traversal attempts, the API against the CLI bit for bit, searches with their events, and concurrent clients.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/conversions.hpp"
#include "io/volume_reader.hpp"
#include "serve/security.hpp"
#include "serve/studio_server.hpp"
#include "serve/web_assets.hpp"
#include "support/test_support.hpp"

namespace vh::serve {
namespace {

using nlohmann::json;

constexpr std::size_t kTestBodyLimit = 256 * 1024;

// One server on data/neghip.nhdr for the whole suite (a Session compiles its kernels once).
class StudioServerTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        auto impl = std::make_shared<vishist::Volume::Impl>();
        Volume volume = read_volume((test::project_dir() / "data/neghip.nhdr").string());
        impl->min_max = volume.min_max();
        impl->volume = std::move(volume);
        impl->volume.path = "data/neghip.nhdr";  // as the command line names it, so files and commands agree
        session_ = std::make_unique<vishist::Session>(vishist::Volume(impl));
        StudioOptions options;
        options.volume_path = "data/neghip.nhdr";
        options.tf_path = (test::project_dir() / "data/neghip.tf.json").string();
        options.max_body_bytes = kTestBodyLimit;
        server_ = std::make_unique<StudioServer>(*session_, options);
        server_->bind(0);
        thread_ = std::thread([] { server_->run(); });
        server_->wait_until_ready();
    }
    static void TearDownTestSuite() {
        server_->stop();
        thread_.join();
        server_.reset();
        session_.reset();
    }

    static httplib::Client client() {
        httplib::Client c("127.0.0.1", server_->port());
        c.set_read_timeout(300, 0);
        return c;
    }
    static httplib::Headers auth() { return {{"X-Vishist-Token", server_->token()}}; }
    static httplib::Result post(const std::string& path, const json& body, httplib::Headers headers = auth()) {
        return client().Post(path.c_str(), headers, body.dump(), "application/json");
    }
    static json tf_file() { return json::parse(test::read_file(test::project_dir() / "data/neghip.tf.json")); }
    // A histogram file without its timing (the one part that differs between two runs).
    static std::string without_timing(const std::string& text) {
        json doc = json::parse(text);
        doc.erase("timing_ms");
        return doc.dump(1);
    }

    static std::unique_ptr<vishist::Session> session_;
    static std::unique_ptr<StudioServer> server_;
    static std::thread thread_;
};
std::unique_ptr<vishist::Session> StudioServerTest::session_;
std::unique_ptr<StudioServer> StudioServerTest::server_;
std::thread StudioServerTest::thread_;

// A raw HTTP/1.1 exchange on loopback (paths and headers no client library would send as they are).
std::string raw_request(int port, const std::string& request) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
        ::close(fd);
        return "";
    }
    timeval timeout{10, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    (void)::send(fd, request.data(), request.size(), 0);
    std::string out;
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) out.append(buf, static_cast<std::size_t>(n));
    ::close(fd);
    return out;
}

// Every byte but unreserved ones as %XX (a query parameter's value).
std::string percent_encoded(const std::string& text) {
    static const char digits[] = "0123456789ABCDEF";
    std::string out;
    for (const unsigned char c : text) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
            out.push_back(static_cast<char>(c));
        } else {
            out.push_back('%');
            out.push_back(digits[c >> 4]);
            out.push_back(digits[c & 15]);
        }
    }
    return out;
}

int status_of(const std::string& response) {
    return response.size() > 12 ? std::atoi(response.substr(9, 3).c_str()) : 0;
}

TEST_F(StudioServerTest, TheTokenIsFreshHexAndEveryRequestNeedsIt) {
    EXPECT_EQ(server_->token().size(), 32u);
    EXPECT_EQ(server_->token().find_first_not_of("0123456789abcdef"), std::string::npos);
    EXPECT_NE(random_token(), random_token());
    EXPECT_EQ(server_->url(), "http://127.0.0.1:" + std::to_string(server_->port()) + "/?token=" + server_->token());
    for (const char* path : {"/", "/api/state", "/studio.css", "/js/app.js", "/api/info", "/nothing"}) {
        auto none = client().Get(path);
        ASSERT_TRUE(none) << path;
        EXPECT_EQ(none->status, 401) << path;
        EXPECT_NE(none->body.find("needs its token"), std::string::npos) << path;
        std::string wrong = server_->token();
        wrong[5] = wrong[5] == 'a' ? 'b' : 'a';
        auto bad = client().Get((std::string(path) + "?token=" + wrong).c_str());
        EXPECT_EQ(bad->status, 403) << path;
        auto bad_header = client().Get(path, {{"X-Vishist-Token", wrong}});
        EXPECT_EQ(bad_header->status, 403) << path;
        auto shorter = client().Get(path, {{"X-Vishist-Token", server_->token().substr(0, 31)}});
        EXPECT_EQ(shorter->status, 403) << path;
    }
    EXPECT_EQ(client().Get(("/api/state?token=" + server_->token()).c_str())->status, 200);
    EXPECT_EQ(client().Get("/api/state", auth())->status, 200);
    // Before reading a body: an unauthenticated POST is refused whatever it holds.
    EXPECT_EQ(client().Post("/api/histogram", "{}", "application/json")->status, 401);
    EXPECT_TRUE(tokens_equal("abc", "abc"));
    EXPECT_FALSE(tokens_equal("abc", "abd"));
    EXPECT_FALSE(tokens_equal("abc", "abcd"));
}

TEST_F(StudioServerTest, OnlyTheLoopbackHostAndThisPortAreServed) {
    const int port = server_->port();
    const std::string p = std::to_string(port);
    for (const std::string& host : std::vector<std::string>{"127.0.0.1:" + p, "localhost:" + p, "LocalHost:" + p}) {
        auto r = client().Get("/api/state", {{"X-Vishist-Token", server_->token()}, {"Host", host}});
        EXPECT_EQ(r->status, 200) << host;
    }
    for (const std::string& host : std::vector<std::string>{"evil.example:" + p, "127.0.0.1", "localhost", "127.0.0.1:" + std::to_string(port + 1),
                                   "127.0.0.2:" + p, "localhost.evil.example:" + p, "[::1]:" + p, "0.0.0.0:" + p}) {
        auto r = client().Get("/api/state", {{"X-Vishist-Token", server_->token()}, {"Host", host}});
        EXPECT_EQ(r->status, 403) << host;
        EXPECT_NE(r->body.find("DNS rebinding"), std::string::npos) << host;
    }
    // No Host header at all (HTTP/1.0).
    EXPECT_EQ(status_of(raw_request(port, "GET /api/state?token=" + server_->token() + " HTTP/1.0\r\n\r\n")), 403);
    // A browser's cross-site request carries its Origin.
    auto cross = client().Get("/api/state", {{"X-Vishist-Token", server_->token()}, {"Origin", "http://evil.example"}});
    EXPECT_EQ(cross->status, 403);
    auto same = client().Get("/api/state", {{"X-Vishist-Token", server_->token()}, {"Origin", "http://127.0.0.1:" + p}});
    EXPECT_EQ(same->status, 200);
    EXPECT_TRUE(allowed_host("127.0.0.1:8765", 8765));
    EXPECT_FALSE(allowed_host("127.0.0.1:87650", 8765));
    EXPECT_FALSE(allowed_host(":8765", 8765));
    EXPECT_FALSE(allowed_origin("https://127.0.0.1:8765", 8765));
}

TEST_F(StudioServerTest, OnlyTheEmbeddedPageIsServedAndTraversalFindsNothing) {
    const std::string token = server_->token();
    auto css = client().Get("/studio.css", auth());
    ASSERT_EQ(css->status, 200);
    EXPECT_EQ(css->body, test::read_file(test::project_dir() / "web/studio.css"));
    EXPECT_EQ(css->get_header_value("X-Content-Type-Options"), "nosniff");
    auto index = client().Get("/", auth());
    ASSERT_EQ(index->status, 200);
    EXPECT_NE(index->body.find("<meta name=\"vishist-token\" content=\"" + token + "\">"), std::string::npos);
    EXPECT_NE(index->body.find("\"/js/app.js\":\"/js/app.js?token=" + token + "\""), std::string::npos);
    EXPECT_EQ(index->body.find("{{"), std::string::npos);
    const std::string csp = index->get_header_value("Content-Security-Policy");
    EXPECT_NE(csp.find("default-src 'none'"), std::string::npos);
    EXPECT_NE(csp.find("script-src 'self' 'nonce-"), std::string::npos);
    const std::string passwd = test::read_file("/etc/passwd");
    const std::string cmake = test::read_file(test::project_dir() / "CMakeLists.txt");
    for (const std::string path : std::vector<std::string>{"/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd", "/..%2f..%2f..%2fetc%2fpasswd",
                                   "/js/../../CMakeLists.txt", "/js/..%2f..%2fCMakeLists.txt", "//etc/passwd",
                                   "/etc/passwd", "/web/index.html", "/CMakeLists.txt", "/js/", "/js", "/index.html",
                                   "/studio.css/../CMakeLists.txt", "/%00", "/js/app.js%00.txt", "/proc/self/environ",
                                   "/api/../CMakeLists.txt", "/..\\..\\CMakeLists.txt"}) {
        const std::string response = raw_request(server_->port(), "GET " + path + "?token=" + token + " HTTP/1.1\r\nHost: 127.0.0.1:" +
                                                                      std::to_string(server_->port()) + "\r\nConnection: close\r\n\r\n");
        const int status = status_of(response);
        EXPECT_TRUE(status == 404 || status == 400) << path << " answered " << status;
        EXPECT_EQ(response.find("root:"), std::string::npos) << path;
        EXPECT_EQ(response.find(cmake.substr(0, 60)), std::string::npos) << path;
    }
    EXPECT_FALSE(passwd.empty());
    // Every embedded file is reachable by its own path, and nothing else.
    for (const std::string& path : web_asset_paths())
        if (path != "/index.html") EXPECT_EQ(client().Get(path.c_str(), auth())->status, 200) << path;
}

TEST_F(StudioServerTest, BodiesOverTheLimitGet413AndBadInputGets400WithOneLine) {
    const std::string big(kTestBodyLimit + 1, ' ');
    auto over = client().Post("/api/histogram", auth(), big, "application/json");
    EXPECT_EQ(over->status, 413);
    EXPECT_NE(over->body.find("larger than " + std::to_string(kTestBodyLimit) + " bytes"), std::string::npos);
    auto message = [](const httplib::Result& r) { return json::parse(r->body).at("error").get<std::string>(); };
    auto malformed = client().Post("/api/histogram", auth(), "{\"views\": [[0, 0]", "application/json");
    EXPECT_EQ(malformed->status, 400);
    EXPECT_EQ(message(malformed).rfind("request: malformed JSON at byte ", 0), 0u) << message(malformed);
    struct Case {
        json body;
        std::string error;
    };
    const std::vector<Case> cases = {
        {{{"views", {{0, 0}}}, {"settings", {{"bins", 0}}}},
         "request: \"settings.bins\" is 0, must be a whole number in [1, 65536]"},
        {{{"views", {{0, 0}}}, {"settings", {{"step", -1}}}}, "request: \"settings.step\" is -1, must be a positive number"},
        {{{"views", {{0, 0}}}, {"settings", {{"ert", 2}}}}, "request: \"settings.ert\" is 2, must be a number in [0, 1]"},
        {{{"views", {{0, 0}}}, {"settings", {{"interpolation", "cubic"}}}},
         "--interpolation must be trilinear or nearest, not 'cubic'"},
        {{{"views", {{0, 0}}}, {"settings", {{"range", {5, 1}}}}}, "--range LO HI needs finite LO <= HI"},
        {{{"views", {{0, 0}}}, {"settings", {{"bins", 32}, {"bogus", 1}}}}, "unknown key \"bogus\""},
        {{{"views", json::array()}}, "\"views\" must be a list of 1 to 4096 [yaw, pitch] pairs"},
        {{{"views", {{0, "x"}}}}, "request: \"views[0][1]\" is string, not a number"},
        {json::object(), "request: has no \"views\""},
        {{{"views", {{0, 0}}}, {"tf", 3}}, "\"tf\" is number, not a TF object"},
    };
    for (const Case& c : cases) {
        auto r = post("/api/histogram", c.body);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 400) << c.body.dump();
        const std::string m = message(r);
        EXPECT_NE(m.find(c.error), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    // A bad TF gets the message `--tf FILE` gives for the same content, the file's path replaced by the TF's name.
    const json bad_tf = {{"opacity", {{0, 0}, {0.5, 2.0}, {1, 1}}}};
    const auto dir = test::temp_dir("serve_bad_tf");
    test::write_file(dir / "bad.json", bad_tf.dump());
    const test::CliRun cli = test::run_vishist("histogram data/neghip.nhdr --tf '" + (dir / "bad.json").string() + "'", dir);
    ASSERT_NE(cli.status, 0);
    std::string expected = cli.err.substr(cli.err.find("vishist: error: ") + 16);
    expected = expected.substr(0, expected.find('\n'));
    expected.replace(expected.find((dir / "bad.json").string()), (dir / "bad.json").string().size(), "bad.json");
    auto r = post("/api/histogram", {{"views", {{0, 0}}}, {"tf", bad_tf}, {"tf_name", "bad.json"}});
    EXPECT_EQ(r->status, 400);
    EXPECT_EQ(message(r), expected);
    // Out of range elsewhere.
    EXPECT_EQ(post("/api/render", {{"size", {0, 10}}})->status, 400);
    EXPECT_EQ(client().Get("/api/info?bins=0", auth())->status, 400);
    EXPECT_EQ(post("/api/tf/export", {{"to", "obj"}})->status, 400);
    EXPECT_EQ(post("/api/optimize", {{"method", "annealing"}, {"interval", {0.2, 0.4}}, {"scale", 2}})->status, 400);
    EXPECT_EQ(post("/api/optimize/cancel", {{"job", 999999}})->status, 404);
}

TEST_F(StudioServerTest, HistogramAnswersTheCliBytesForTheSameInputs) {
    const auto dir = test::temp_dir("serve_histogram");
    struct Case {
        std::string args;
        json views, settings;
    };
    json sweep = json::array();
    for (const vishist::View& v : vishist::view_sweep(8, 15.0)) sweep.push_back({v.yaw, v.pitch});
    const std::vector<Case> cases = {
        {"--yaw 30 --pitch 20", {{30, 20}}, json::object()},
        {"--views 8 --pitch 15 --bins 64 --step 0.5 --interpolation nearest", sweep,
         {{"bins", 64}, {"step", 0.5}, {"interpolation", "nearest"}}},
        {"--yaw 123.4 --pitch -33 --ray-spacing 1.5 --tf-entries 1024 --ert 0.01 --range 10 200", {{123.4, -33}},
         {{"ray_spacing", 1.5}, {"tf_entries", 1024}, {"ert", 0.01}, {"range", {10, 200}}}},
        {"--yaw 45 --precision float", {{45, 0}}, {{"precision", "float"}}},
    };
    for (const Case& c : cases) {
        const test::CliRun cli =
            test::run_vishist("histogram data/neghip.nhdr --tf data/neghip.tf.json " + c.args + " --json '" +
                                  (dir / "cli.json").string() + "'", dir);
        ASSERT_EQ(cli.status, 0) << cli.err;
        auto r = post("/api/histogram", {{"tf", tf_file()}, {"tf_name", "data/neghip.tf.json"}, {"views", c.views},
                                         {"settings", c.settings}});
        ASSERT_EQ(r->status, 200) << r->body;
        EXPECT_EQ(r->get_header_value("X-Vishist-Run-Cache"), "off");
        EXPECT_EQ(without_timing(r->body), without_timing(test::read_file(dir / "cli.json"))) << c.args;
        EXPECT_TRUE(json::parse(r->body).at("timing_ms").contains("compute"));
    }
    // Through the run cache (the studio's live edits): the cache is built once for the view, then hit; the numbers
    // equal the CLI's to 1e-12 relative, counts exactly (docs/semantics.md "run cache").
    const test::CliRun cli = test::run_vishist(
        "histogram data/neghip.nhdr --tf data/neghip.tf.json --yaw 17 --pitch 5 --json '" + (dir / "cli.json").string() + "'", dir);
    ASSERT_EQ(cli.status, 0);
    const json expected = json::parse(test::read_file(dir / "cli.json"));
    for (const char* want : {"built", "hit"}) {
        auto r = post("/api/histogram", {{"tf", tf_file()}, {"views", {{17, 5}}}, {"settings", {{"run_cache", true}}}});
        ASSERT_EQ(r->status, 200);
        EXPECT_EQ(r->get_header_value("X-Vishist-Run-Cache"), want);
        const json got = json::parse(r->body).at("views")[0];
        const json& e = expected.at("views")[0];
        EXPECT_EQ(got.at("count"), e.at("count"));
        for (std::size_t b = 0; b < e.at("visibility").size(); ++b)
            EXPECT_NEAR(got.at("visibility")[b].get<double>(), e.at("visibility")[b].get<double>(),
                        1e-12 * std::max(1e-300, e.at("visibility")[b].get<double>()) + 1e-300);
    }
}

TEST_F(StudioServerTest, RenderInfoGoalAndTfExportAnswerTheCliBytes) {
    const auto dir = test::temp_dir("serve_bytes");
    ASSERT_EQ(test::run_vishist("render data/neghip.nhdr --tf data/neghip.tf.json --yaw 30 --pitch 20 --size 96 80 "
                                "--step 0.5 -o '" + (dir / "cli.png").string() + "'", dir).status, 0);
    auto png = post("/api/render", {{"tf", tf_file()}, {"view", {30, 20}}, {"size", {96, 80}}, {"settings", {{"step", 0.5}}}});
    ASSERT_EQ(png->status, 200);
    EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
    EXPECT_EQ(png->body, test::read_file(dir / "cli.png"));
    auto png_get = client().Get(("/api/render?q=" + percent_encoded(json{{"tf", tf_file()}, {"view", {30, 20}},
                                 {"size", {96, 80}}, {"settings", {{"step", 0.5}}}}.dump())).c_str(), auth());
    ASSERT_EQ(png_get->status, 200);
    EXPECT_EQ(png_get->body, png->body);

    for (const int bins : {16, 200}) {
        const test::CliRun info = test::run_vishist("info data/neghip.nhdr --json --bins " + std::to_string(bins), dir);
        ASSERT_EQ(info.status, 0);
        EXPECT_EQ(client().Get(("/api/info?bins=" + std::to_string(bins)).c_str(), auth())->body, info.out);
    }

    ASSERT_EQ(test::run_vishist("histogram data/neghip.nhdr --tf data/neghip.tf.json --yaw 10 --json '" +
                                (dir / "h.json").string() + "'", dir).status, 0);
    const test::CliRun goal =
        test::run_vishist("goal '" + (dir / "h.json").string() + "' --interval 0.5 0.8 --scale 2", dir);
    ASSERT_EQ(goal.status, 0);
    auto api_goal = post("/api/goal", {{"histogram", json::parse(test::read_file(dir / "h.json"))},
                                       {"interval", {0.5, 0.8}}, {"scale", 2}, {"source", (dir / "h.json").string()}});
    ASSERT_EQ(api_goal->status, 200);
    EXPECT_EQ(api_goal->body, goal.out);

    for (const std::string to : std::vector<std::string>{"vishist", "paraview", "slicer", "itf", "tfi"}) {
        const test::CliRun convert = test::run_vishist(
            "tf convert data/neghip.tf.json - --to " + to + (to == "slicer" ? " --range 0 255" : ""), dir);
        ASSERT_EQ(convert.status, 0) << convert.err;
        json body = {{"tf", tf_file()}, {"to", to}};
        if (to == "slicer") body["range"] = {0, 255};
        auto r = post("/api/tf/export", body);
        ASSERT_EQ(r->status, 200) << r->body;
        EXPECT_EQ(r->body, convert.out) << to;
        // ... and each reads back (through the import table) as the same opacity points.
        auto back = post("/api/tf/import", {{"text", r->body}, {"name", "studio." + to}, {"range", {0, 255}}});
        ASSERT_EQ(back->status, 200) << back->body;
        const json points = json::parse(back->body).at("tf").at("opacity");
        const json original = tf_file().at("opacity");
        ASSERT_GE(points.size(), original.size()) << to;
        for (const json& p : original) {
            bool found = false;
            for (const json& q : points)
                found = found || (std::abs(q[0].get<double>() - p[0].get<double>()) < 1e-6 &&
                                  std::abs(q[1].get<double>() - p[1].get<double>()) < 2e-3);
            EXPECT_TRUE(found) << to << ": " << p.dump() << " in " << points.dump();
        }
    }
}

TEST_F(StudioServerTest, LinkedViewsSumToTheHistogramAndARayListsItsBins) {
    // Over the histogram's own ray grid the pixels' bin visibilities add up to the view's S_b.
    const json tf = tf_file();
    auto hist = post("/api/histogram", {{"tf", tf}, {"views", {{30, 20}}}});
    const json view = json::parse(hist->body).at("views")[0];
    const json image = json::parse(hist->body).at("settings").at("image");
    auto bins = post("/api/ray_bins", {{"tf", tf}, {"view", {30, 20}}});
    ASSERT_EQ(bins->status, 200) << bins->body;
    const int w = std::stoi(bins->get_header_value("X-Vishist-Width")), h = std::stoi(bins->get_header_value("X-Vishist-Height"));
    EXPECT_EQ(w, image[0].get<int>());
    EXPECT_EQ(h, image[1].get<int>());
    ASSERT_EQ(bins->body.size(), sizeof(float) * w * h * 32u);
    std::vector<double> sums(32, 0.0);
    const auto* values = reinterpret_cast<const float*>(bins->body.data());
    for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h * 32; ++i) sums[i / (static_cast<std::size_t>(w) * h)] += values[i];
    for (int b = 0; b < 32; ++b)
        EXPECT_NEAR(sums[b], view.at("visibility_sum")[b].get<double>(), 1e-5 * view.at("visibility_sum")[b].get<double>() + 1e-9) << b;
    // One ray: its samples in order, T falling by each sample's opacity, its per-bin sums those of ray_bins.
    const int x = w / 2, y = h / 2;
    auto ray = post("/api/ray", {{"tf", tf}, {"view", {30, 20}}, {"pixel", {x, y}}});
    ASSERT_EQ(ray->status, 200) << ray->body;
    const json r = json::parse(ray->body);
    ASSERT_FALSE(r.at("samples").empty());
    double t = 1.0;
    for (const json& s : r.at("samples")) {
        EXPECT_DOUBLE_EQ(s[4].get<double>(), t);
        EXPECT_DOUBLE_EQ(s[5].get<double>(), t * s[3].get<double>());
        t *= 1.0 - s[3].get<double>();
    }
    for (int b = 0; b < 32; ++b)
        EXPECT_NEAR(r.at("visibility_sum")[b].get<double>(), values[(static_cast<std::size_t>(b) * h + y) * w + x], 1e-6);
    EXPECT_EQ(post("/api/ray", {{"tf", tf}, {"pixel", {w + 5, 0}}})->status, 400);
}

// Reads a search's server-sent events until it ends; returns (event name, data) pairs.
std::vector<std::pair<std::string, json>> read_events(int port, const std::string& token, int job) {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(600, 0);
    std::string stream;
    auto r = c.Get(("/api/optimize/events?job=" + std::to_string(job) + "&token=" + token).c_str(),
                   [&](const char* data, std::size_t n) {
                       stream.append(data, n);
                       return true;
                   });
    std::vector<std::pair<std::string, json>> events;
    if (!r || r->status != 200) return events;
    std::size_t at = 0;
    for (std::size_t end; (end = stream.find("\n\n", at)) != std::string::npos; at = end + 2) {
        const std::string block = stream.substr(at, end - at);
        if (block.rfind("event: ", 0) != 0) continue;
        const std::size_t nl = block.find('\n');
        events.emplace_back(block.substr(7, nl - 7), json::parse(block.substr(nl + 7)));
    }
    return events;
}

TEST_F(StudioServerTest, AGradientSearchStreamsItsProgressAndEndsWithTheCliResult) {
    const auto dir = test::temp_dir("serve_search");
    const test::CliRun cli = test::run_vishist(
        "optimize data/neghip.nhdr --tf data/neghip.tf.json --yaw 30 --pitch 20 --interval 0.2 0.4 --scale 2 "
        "--method gradient --ray-spacing 2 -o '" + (dir / "result.tf.json").string() + "'", dir);
    ASSERT_EQ(cli.status, 0) << cli.err;
    auto start = post("/api/optimize", {{"tf", tf_file()}, {"view", {30, 20}}, {"interval", {0.2, 0.4}}, {"scale", 2},
                                        {"settings", {{"ray_spacing", 2}}}});
    ASSERT_EQ(start->status, 202) << start->body;
    const int job = json::parse(start->body).at("job").get<int>();
    const auto events = read_events(server_->port(), server_->token(), job);
    ASSERT_GE(events.size(), 2u);
    EXPECT_EQ(events.front().first, "progress");
    ASSERT_EQ(events.back().first, "result") << events.back().second.dump();
    const json result = events.back().second;
    const json cli_tf = json::parse(test::read_file(dir / "result.tf.json"));
    EXPECT_EQ(result.at("tf").at("opacity"), cli_tf.at("opacity"));
    EXPECT_LT(result.at("result_distance").get<double>(), result.at("start_distance").get<double>());
    EXPECT_EQ(result.at("report").at("method"), "gradient");
    // A late reader gets the whole stream again.
    EXPECT_EQ(read_events(server_->port(), server_->token(), job).back().first, "result");
}

TEST_F(StudioServerTest, ACancelledSearchEndsAndEditsWaitingBehindItKeepTheLatestOnly) {
    auto start = post("/api/optimize", {{"tf", tf_file()}, {"view", {0, 0}}, {"interval", {0.2, 0.4}}, {"scale", 2},
                                        {"method", "ga"}, {"population", 40}, {"generations", 100000}});
    ASSERT_EQ(start->status, 202) << start->body;
    const int job = json::parse(start->body).at("job").get<int>();
    EXPECT_EQ(post("/api/optimize", {{"interval", {0.2, 0.4}}, {"scale", 2}})->status, 409);  // one search at a time
    // Two edits of one client while the search holds the device: the first is superseded by the second.
    httplib::Headers same_client = auth();
    same_client.emplace("X-Vishist-Client", "test-client");
    std::atomic<int> first_status{0};
    std::thread first([&] {
        first_status = post("/api/histogram", {{"views", {{1, 0}}}}, same_client)->status;
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    std::thread second_and_cancel([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(700));
        EXPECT_EQ(post("/api/optimize/cancel", {{"job", job}})->status, 200);
    });
    auto second = post("/api/histogram", {{"views", {{2, 0}}}}, same_client);
    first.join();
    second_and_cancel.join();
    EXPECT_EQ(first_status.load(), 409);
    ASSERT_EQ(second->status, 200);
    EXPECT_EQ(json::parse(second->body).at("views")[0].at("yaw").get<double>(), 2.0);
    const auto events = read_events(server_->port(), server_->token(), job);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events.back().first, "cancelled");
}

TEST_F(StudioServerTest, EightConcurrentClientsEachGetTheirOwnHistograms) {
    constexpr int kClients = 8, kRequests = 4;
    auto body = [](int c, int k) {
        const double a = 0.1 + 0.1 * c + 0.02 * k;
        return json{{"tf", {{"opacity", {{0, 0}, {0.5, a}, {1, 1}}}}}, {"views", {{10.0 * c, 5.0 * k}}},
                    {"settings", {{"bins", 16 + c}}}};
    };
    std::vector<std::vector<std::string>> answers(kClients, std::vector<std::string>(kRequests));
    std::vector<std::thread> threads;
    for (int c = 0; c < kClients; ++c)
        threads.emplace_back([&, c] {
            httplib::Headers headers = auth();
            headers.emplace("X-Vishist-Client", "client-" + std::to_string(c));
            for (int k = 0; k < kRequests; ++k) {
                auto r = post("/api/histogram", body(c, k), headers);
                answers[c][k] = r ? std::to_string(r->status) + "\n" + without_timing(r->body) : "no answer";
            }
        });
    for (auto& t : threads) t.join();
    // The same requests one at a time give the same bytes.
    for (int c = 0; c < kClients; ++c)
        for (int k = 0; k < kRequests; ++k) {
            auto r = post("/api/histogram", body(c, k));
            EXPECT_EQ(answers[c][k], "200\n" + without_timing(r->body)) << "client " << c << " request " << k;
        }
}

}  // namespace
}  // namespace vh::serve

// `vishist distance A.json B.json`: the distance (EMD by default) between the histograms of two histogram files.
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "analysis/distance.hpp"
#include "analysis/emd_hat.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "io/histogram_json.hpp"

namespace vh::cli {

namespace {

struct DistanceCliOptions {
    std::string a, b;
    std::string metric = "emd";
    std::string field = "visibility";
    std::string solver = "auto";
    std::string init = "vogel";
    int view = 0;
    std::string json;
};

const std::vector<double>& pick(const HistogramRun& run, const DistanceCliOptions& o, const std::string& path) {
    if (run.views.empty()) throw InputError(path, "the file has no views");
    if (o.view < 0 || o.view >= static_cast<int>(run.views.size()))
        throw UsageError("--view " + std::to_string(o.view) + " is out of range: " + path + " has " +
                         std::to_string(run.views.size()) + " view(s)");
    const ViewHistogram& v = run.views[static_cast<std::size_t>(o.view)];
    if (o.field == "visibility_sum" && v.visibility_sum.empty() && !v.visibility.empty())
        throw InputError(path, "view " + std::to_string(o.view) + " has no visibility_sum");
    return o.field == "visibility" ? v.visibility : v.visibility_sum;
}

void run_distance(const DistanceCliOptions& o) {
    DistanceOptions options;
    parse_metric(o.metric, options);
    options.solver = parse_emd_solver(o.solver);
    options.init = parse_emd_init(o.init);
    if (o.field != "visibility" && o.field != "visibility_sum")
        throw UsageError("--field must be visibility or visibility_sum, got '" + o.field + "'");
    const HistogramRun ra = read_histogram_json(o.a);
    const HistogramRun rb = read_histogram_json(o.b);
    const std::vector<double>& a = pick(ra, o, o.a);
    const std::vector<double>& b = pick(rb, o, o.b);
    if (a.size() != b.size())
        throw UsageError("the histograms have different bin counts: " + o.a + " has " + std::to_string(a.size()) +
                         ", " + o.b + " has " + std::to_string(b.size()));
    // Name the file, not just the operand, when a value is bad.
    try {
        validate_histogram(a, "A");
    } catch (const UsageError& e) {
        throw InputError(o.a, std::string(e.what()) + " (" + o.field + ", view " + std::to_string(o.view) + ")");
    }
    try {
        validate_histogram(b, "B");
    } catch (const UsageError& e) {
        throw InputError(o.b, std::string(e.what()) + " (" + o.field + ", view " + std::to_string(o.view) + ")");
    }
    double d = 0.0;
    std::string solver = "-";
    nlohmann::json gradient;  // emd-hat only: d distance / d a_i and / d b_j
    if (options.metric == Metric::Emd) {
        const EmdResult r = emd_detailed(a, b, options);
        d = r.distance;
        solver = r.method;
    } else if (options.metric == Metric::EmdHat) {
        const EmdHatResult r = emd_hat_detailed(a, b, options);
        d = r.value;
        solver = r.method;
        gradient = nlohmann::json{{"a", r.grad_a}, {"b", r.grad_b}};
    } else {
        d = distance(a, b, options);
    }
    const std::string name = metric_name(options);
    // With --json - standard output carries the JSON alone, so the line goes to stderr.
    std::fprintf(o.json == "-" ? stderr : stdout, "%s %.10g\n", name.c_str(), d);
    if (!o.json.empty()) {
        nlohmann::json j;
        j["metric"] = name;
        j["solver"] = solver;
        // JSON has no infinity: +inf (exactly one histogram empty) is written as null with "infinite": true.
        if (std::isinf(d)) {
            j["distance"] = nullptr;
            j["infinite"] = true;
        } else {
            j["distance"] = d;
        }
        j["view"] = o.view;
        j["field"] = o.field;
        j["a"] = o.a;
        j["b"] = o.b;
        j["bins"] = a.size();
        if (!gradient.is_null()) j["gradient"] = gradient;
        write_text_atomically(o.json, j.dump(2) + "\n");
    }
}

}  // namespace

void add_distance_command(CLI::App& app) {
    auto o = std::make_shared<DistanceCliOptions>();
    CLI::App* cmd = app.add_subcommand("distance", "Distance between the histograms of two histogram files (docs/semantics.md, Distances)");
    cmd->add_option("A", o->a, "First histogram file (JSON)")->required();
    cmd->add_option("B", o->b, "Second histogram file (JSON); intersection normalises by B")->required();
    cmd->add_option("--metric", o->metric, metric_choices("|"))->capture_default_str();
    cmd->add_option("--view", o->view, "View index in both files")->capture_default_str();
    cmd->add_option("--field", o->field, "visibility (M) or visibility_sum (S)")->capture_default_str();
    cmd->add_option("--solver", o->solver, "EMD solver: auto|simplex|fast")->capture_default_str();
    cmd->add_option("--init", o->init, "Simplex initial solution: vogel|northwest")->capture_default_str();
    cmd->add_option("--json", o->json, "Also write the result as JSON to this file");
    cmd->callback([o] { run_distance(*o); });
}

}  // namespace vh::cli

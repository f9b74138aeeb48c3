// `vishist optimize`: search a TF whose visibility histogram is near a goal (docs/semantics.md, TF search), by GA,
// depth heuristic or gradient.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cl/cl_runtime.hpp"
#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/output_file.hpp"
#include "dist/view_split.hpp"
#include "io/histogram_json.hpp"
#include "render/histogram_engine.hpp"
#include "render/histogram_run.hpp"
#include "render/view_geometry.hpp"
#include "search/search.hpp"

namespace vh::cli {

namespace {

struct OptimizeOptions {
    VolumeOptions volume;
    SettingsOptions settings;
    std::string tf, goal, method;
    std::vector<double> interval;
    double scale = 1.0, add = 0.0;
    double yaw = 0.0, pitch = 0.0;
    GaOptions ga;
    std::string crossover = "one-point", metric = "emd-hat";
    double factor = 0.0;
    std::vector<double> outside;
    std::string output, report, histograms, device;
    GradientOptions gradient;
    std::string aggregate = "mean";
    ProgressOptions progress;
};

struct Given {
    bool scale, add, interval, goal, yaw, pitch, bins, factor;
};

// The opacity points of `tf` in normalised space (the gradient method's knots live there).
TransferFunction normalized(TransferFunction tf, double lo, double hi) {
    if (tf.data_space)
        for (OpacityPoint& p : tf.opacity) p.x = hi > lo ? std::clamp((p.x - lo) / (hi - lo), 0.0, 1.0) : 0.0;
    tf.data_space = false;
    tf.color.clear();
    return tf;
}

void run_optimize(OptimizeOptions o, const Given& given, const dist::World& world) {
    SearchRequest q;
    q.method = parse_search_method(o.method);
    q.ga = o.ga;
    q.ga.crossover = parse_crossover(o.crossover);
    if (!o.outside.empty()) {
        q.ga.outside_low = o.outside[0];
        q.ga.outside_high = o.outside[1];
    }
    parse_metric(o.metric, q.ga.metric);
    q.aggregate = parse_aggregate(o.aggregate);
    if (given.factor) {
        if (q.method != SearchMethod::Heuristic) throw UsageError("--factor belongs to --method heuristic");
        q.heuristic_factor = o.factor;
    }
    if (given.goal) {
        if (given.interval || given.scale || given.add)
            throw UsageError("--goal takes its interval and amount from the goal file; leave out --interval/--scale/--add");
        const GoalFile goal = read_goal_file(o.goal);
        if (given.bins && o.settings.at("bins").integer != static_cast<std::int64_t>(goal.goal.size()))
            throw UsageError("--bins " + std::to_string(o.settings.at("bins").integer) + " differs from the goal's " +
                             std::to_string(goal.goal.size()) + " bins");
        o.settings.at("bins").integer = static_cast<std::int64_t>(goal.goal.size());
        q.goal = goal.goal;
        q.interval = goal.interval;
        q.amount = goal.amount;
        if (goal.views.size() > 1) {
            // A multi-view goal: its views are searched together (docs/search.md).
            if (given.yaw || given.pitch)
                throw UsageError("--goal " + o.goal + " holds " + std::to_string(goal.views.size()) +
                                 " views; leave out --yaw/--pitch");
            for (const GoalView& v : goal.views) {
                q.views.push_back(v.view);
                q.view_goals.push_back(v.goal);
            }
        }
        if (!given.yaw) o.yaw = goal.view.yaw;
        if (!given.pitch) o.pitch = goal.view.pitch;
    } else {
        if (!given.interval) throw UsageError("give --goal FILE, or --interval X0 X1 with --scale F (or --add D)");
        if (given.scale == given.add) throw UsageError("with --interval give exactly one of --scale F and --add D");
        q.interval = {o.interval[0], o.interval[1]};
        q.amount = given.scale ? GoalAmount{GoalKind::Scale, o.scale, {}} : GoalAmount{GoalKind::Add, o.add, {}};
        validate(q.interval);
        validate(q.amount);
    }
    q.view = {o.yaw, o.pitch};
    q.settings = resolve(o.settings);
    if (q.method == SearchMethod::Genetic) validate(q.ga, q.settings.tf_entries);
    if (q.method == SearchMethod::Gradient) {
        q.gradient = o.gradient;
        validate(q.gradient);  // before the work, so a bad option gives its error line alone
    }

    // A wrong output path fails now, not after the search (rank 0 alone writes).
    if (world.is_root()) {
        check_output_path(o.output);
        if (!o.report.empty()) check_output_path(o.report);
        if (!o.histograms.empty())
            for (const char* name : {".start.json", ".goal.json", ".result.json"}) check_output_path(o.histograms + name);
    }
    const Volume volume = load_volume(o.volume);
    ClRuntime runtime = open_runtime(o.device, static_cast<std::size_t>(world.local_rank()), volume);
    const KernelConfig config = kernel_config_for(runtime, q.settings);
    HistogramEngine engine(runtime, volume, config);
    const auto [lo, hi] = engine.value_range(q.settings);
    TransferFunction start_tf;
    if (o.tf.empty()) {
        q.start = sample_table(ramp_transfer_function(), q.settings.tf_entries, lo, hi);
    } else {
        q.start = read_tf_table_file(o.tf, q.settings.tf_entries, lo, hi,
                                     std::min({volume.spacing[0], volume.spacing[1], volume.spacing[2]}));
        start_tf = read_tf_colours(o.tf);
    }
    if (q.start.rows != 1) throw UsageError(o.tf + ": the start TF must be one-dimensional (its table has several rows)");
    const ViewGeometry g = make_view_geometry(volume, q.view, q.settings.step, q.settings.ray_spacing);
    if (q.views.size() > 1)
        std::fprintf(stderr, "vishist: %s on %s, %zu views (%s of their distances), %d bins\n", o.method.c_str(),
                     volume.path.c_str(), q.views.size(), to_string(q.aggregate).c_str(), q.settings.bins);
    else
        std::fprintf(stderr, "vishist: %s on %s, view (%g, %g), image %dx%d, %d samples/ray, %d bins\n",
                     o.method.c_str(), volume.path.c_str(), q.view.yaw, q.view.pitch, g.width, g.height,
                     g.samples_per_ray, q.settings.bins);

    // Under mpirun every rank runs the same search: rank 0 alone shows progress.
    const std::unique_ptr<ProgressReporter> progress =
        world.is_root() ? make_progress(o.progress, "optimize", "histograms") : nullptr;
    if (progress) {
        progress->advance(0, 1);  // starts the clock before the first evaluation
        q.progress = [&progress](std::uint64_t done, std::uint64_t total) { progress->advance(std::min(done, total), total); };
    }
    if (q.method == SearchMethod::Gradient) {
        // The knots start from the start's control points (normalised); a table-only start has none.
        if (o.tf.empty()) q.start_points = ramp_transfer_function();
        else if (!start_tf.opacity.empty()) q.start_points = normalized(start_tf, lo, hi);
    }
    if (world.size() > 1) {
        // Each batch of TFs (a GA generation, the heuristic's factor grid) split across the ranks; every rank runs
        // the same search on the gathered histograms, rank 0 alone reports and writes.
        q.evaluate_batch = [&world, &engine, &q](const std::vector<TfTable>& tables, const std::vector<View>& views) {
            return dist::evaluate_batch(world, engine, tables, q.settings, views);
        };
        if (!world.is_root()) q.progress = nullptr;
    }
    const SearchOutcome out = run_search(engine, q);
    if (!world.is_root()) return;
    if (progress) progress->finish();
    if (out.gradient) {
        // An ordinary control-point TF in the start's space, the start's colour unchanged.
        TransferFunction result = out.gradient->tf;
        result.color = start_tf.color;
        if (start_tf.data_space) {
            result.data_space = true;
            for (OpacityPoint& p : result.opacity) p.x = lo + p.x * (hi - lo);
        }
        write_transfer_function(result, o.output);
    } else {
        write_tf_table_file(out.result, start_tf.data_space ? TransferFunction{} : start_tf, o.output);
    }
    SearchReport report = make_report(q, out, engine);
    report.extra["start_tf"] = o.tf.empty() ? std::string("ramp") : o.tf;
    report.extra["result_tf"] = o.output;
    if (given.goal) report.extra["goal_file"] = o.goal;
    report.extra["device"] = runtime.description();
    if (!o.report.empty()) write_text_atomically(o.report, to_json(report).dump(1) + "\n");
    if (!o.histograms.empty()) {
        const char* names[3] = {"start", "goal", "result"};
        const std::vector<double>* hists[3] = {&out.start_histogram, &out.goal, &out.result_histogram};
        for (int i = 0; i < 3; ++i) {
            std::vector<ViewHistogram> views;
            if (out.views.empty()) {
                ViewHistogram v;
                v.view = q.view;
                v.visibility = *hists[i];
                views.push_back(v);
            } else {
                const std::vector<std::vector<double>>* per_view[3] = {&out.view_start, &out.view_goal,
                                                                       &out.view_result};
                for (std::size_t k = 0; k < out.views.size(); ++k) {
                    ViewHistogram v;
                    v.view = out.views[k];
                    v.visibility = (*per_view[i])[k];
                    views.push_back(v);
                }
            }
            const HistogramRun run =
                make_histogram_run(volume, q.settings, {lo, hi}, runtime.description(),
                                   std::string(names[i]) + " of vishist optimize --method " + o.method, views);
            const std::string path = o.histograms + "." + names[i] + ".json";
            write_histogram_json(run, path);
            std::fprintf(stderr, "vishist: wrote %s\n", path.c_str());
        }
    }
    auto show = [](const std::optional<double>& v) { return v ? std::to_string(*v) : std::string("undefined"); };
    std::fprintf(stderr,
                 "vishist: %s distance %.6g -> %.6g, increase %s of %s asked, %llu evaluations, %.2f s; wrote %s\n",
                 report.metric.c_str(), out.start_distance, out.result_distance, show(out.increase_reached).c_str(),
                 show(out.increase_asked).c_str(), static_cast<unsigned long long>(out.evaluations), out.wall_seconds,
                 o.output.c_str());
    if (!o.report.empty()) std::fprintf(stderr, "vishist: wrote %s\n", o.report.c_str());
}

}  // namespace

void add_optimize_command(CLI::App& app, const dist::World& world) {
    auto o = std::make_shared<OptimizeOptions>();
    CLI::App* cmd = app.add_subcommand("optimize", "Search a TF whose visibility histogram is near a goal (docs/semantics.md, TF search)");
    add_volume_options(*cmd, o->volume);
    cmd->add_option("--tf", o->tf, "Starting TF JSON (default: the ramp alpha = x)");
    CLI::Option* goal = cmd->add_option("--goal", o->goal, "Goal file written by `vishist goal`");
    CLI::Option* interval = cmd->add_option("--interval", o->interval, "Instead of --goal: interval X0 X1")->expected(2);
    CLI::Option* scale = cmd->add_option("--scale", o->scale, "With --interval: goal = F * start on the interval");
    CLI::Option* add = cmd->add_option("--add", o->add, "With --interval: goal = max(0, start + D) on the interval");
    cmd->add_option("--method", o->method, "ga, heuristic or gradient")
        ->check(CLI::IsMember({"ga", "heuristic", "gradient"}))->required();
    CLI::Option* yaw = cmd->add_option("--yaw", o->yaw, "View yaw in degrees (default: the goal's, else 0)")->check(finite_number());
    CLI::Option* pitch = cmd->add_option("--pitch", o->pitch, "View pitch in degrees (default: the goal's, else 0)")->check(finite_number());
    cmd->add_option("--seed", o->ga.seed, "GA random seed")->capture_default_str();
    cmd->add_option("--population", o->ga.population, "GA population P (even)")->capture_default_str();
    cmd->add_option("--excluded", o->ga.excluded, "GA: the U least fit left out of selection")->capture_default_str();
    cmd->add_option("--generations", o->ga.generations, "GA generations (the initial one included)")->capture_default_str();
    cmd->add_option("--p-c", o->ga.p_c, "GA crossover probability")->capture_default_str();
    cmd->add_option("--p-m", o->ga.p_m, "GA mutation probability per gene")->capture_default_str();
    cmd->add_option("--crossover", o->crossover, "GA crossover: one-point or two-point")->capture_default_str();
    cmd->add_option("--metric", o->metric, "Distance: " + metric_choices(", "))
        ->capture_default_str();
    cmd->add_option("--random-share", o->ga.random_share, "GA: share of fully random tables in the first generation")
        ->capture_default_str();
    cmd->add_option("--intervals", o->ga.intervals, "GA: equal TF intervals scaled by one random factor each")
        ->capture_default_str();
    cmd->add_option("--elite", o->ga.elite, "GA: fittest members copied unchanged to the next generation")
        ->capture_default_str();
    const GaOptions ga_defaults;
    cmd->add_option("--outside-factor", o->outside,
                    "GA: range LO HI of the random factors outside the goal interval (default " +
                        CLI::detail::to_string(ga_defaults.outside_low) + " " +
                        CLI::detail::to_string(ga_defaults.outside_high) + ")")
        ->expected(2);
    cmd->add_flag("!--no-start", o->ga.include_start, "GA: leave the start TF itself out of the first generation");
    CLI::Option* factor = cmd->add_option("--factor", o->factor,
                                          "Heuristic: opacity factor inside the interval (default: the increase asked)");
    cmd->add_option("--control-points", o->gradient.max_control_points,
                    "Gradient: at most K control points of the result TF")->capture_default_str();
    cmd->add_option("--roughness", o->gradient.roughness, "Gradient: weight of the roughness penalty (docs/search.md)")
        ->capture_default_str();
    cmd->add_option("--mass-weight", o->gradient.mass_weight,
                    "Gradient: weight of the interval-mass (increase) term")->capture_default_str();
    cmd->add_option("--max-evaluations", o->gradient.max_evaluations,
                    "Gradient: budget in histogram evaluations (a value-and-gradient call counts 3)")->capture_default_str();
    cmd->add_option("--algorithm", o->gradient.algorithm, "Gradient: NLopt algorithm lbfgs, mma or slsqp")
        ->capture_default_str();
    add_settings_options(*cmd, o->settings);
    CLI::Option* bins = cmd->get_option("--bins");
    cmd->add_option("-o,--output", o->output, "Result TF JSON (with the exact table under \"table\")")->required();
    cmd->add_option("--report", o->report, "Report JSON: histograms, distances, increase, evaluations, time");
    cmd->add_option("--histograms", o->histograms, "Write PREFIX.start.json, PREFIX.goal.json, PREFIX.result.json histogram files (for plot)");
    add_device_option(*cmd, o->device);
    cmd->add_option("--aggregate", o->aggregate,
                    "With a multi-view --goal: minimise the mean or the max of the views' distances")
        ->check(CLI::IsMember({"mean", "max"}))->capture_default_str();
    add_progress_options(*cmd, o->progress);
    cmd->callback([o, goal, interval, scale, add, yaw, pitch, bins, factor, &world] {
        const Given given{scale->count() > 0, add->count() > 0, interval->count() > 0, goal->count() > 0,
                          yaw->count() > 0,   pitch->count() > 0, bins->count() > 0,   factor->count() > 0};
        run_optimize(*o, given, world);
    });
}

}  // namespace vh::cli

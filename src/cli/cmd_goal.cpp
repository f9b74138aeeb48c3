// `vishist goal`: a goal histogram (docs/semantics.md, Goals) from one view (or all views) of a histogram file: scaled or shifted on an
// interval, or multiplied by a piecewise-linear curve.
#include <cstdio>
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "io/histogram_json.hpp"
#include "search/goal.hpp"

namespace vh::cli {

namespace {

struct GoalOptions {
    std::string histogram;
    std::vector<double> interval;
    double scale = 1.0, add = 0.0;
    std::string curve;
    int view = 0;
    bool all_views = false;
    std::string output;
};

void run_goal(const GoalOptions& o, bool has_scale, bool has_add, bool has_view) {
    const bool has_curve = !o.curve.empty();
    if (static_cast<int>(has_scale) + static_cast<int>(has_add) + static_cast<int>(has_curve) != 1)
        throw UsageError("goal: give exactly one of --scale F, --add D and --curve FILE");
    if (!has_curve && o.interval.empty()) throw UsageError("goal: --scale and --add need --interval X0 X1");
    if (o.all_views && has_view) throw UsageError("goal: give --view I or --all-views, not both");
    GoalAmount amount = has_scale ? GoalAmount{GoalKind::Scale, o.scale, {}} : GoalAmount{GoalKind::Add, o.add, {}};
    if (has_curve) amount = {GoalKind::Curve, 1.0, read_curve_file(o.curve)};
    validate(amount);
    const HistogramRun run = read_histogram_json(o.histogram);
    if (run.views.empty()) throw InputError(o.histogram, "holds no views");
    if (o.view < 0 || o.view >= static_cast<int>(run.views.size()))
        throw UsageError("--view " + std::to_string(o.view) + " is out of range: " + o.histogram + " has " +
                         std::to_string(run.views.size()) + " view(s), 0 .. " + std::to_string(run.views.size() - 1));
    const int bins = static_cast<int>(run.views[static_cast<std::size_t>(o.view)].visibility.size());
    // With --curve and no --interval, the increase is reported on the bins the curve changes.
    const Interval interval = o.interval.empty() ? curve_interval(amount.curve, bins)
                                                 : Interval{o.interval.at(0), o.interval.at(1)};
    validate(interval);
    std::vector<std::size_t> picked;
    if (o.all_views)
        for (std::size_t v = 0; v < run.views.size(); ++v) picked.push_back(v);
    else
        picked.push_back(static_cast<std::size_t>(o.view));
    const GoalFile goal = make_goal_file(run, picked, interval, amount, o.histogram);
    if (o.output.empty()) {
        std::cout << to_json(goal).dump(1) << "\n";
        return;
    }
    write_goal_file(goal, o.output);
    const std::vector<int> in = interval_bins(static_cast<int>(goal.goal.size()), interval);
    double before = 0.0, after = 0.0;
    for (const GoalView& v : goal.views) {
        before += interval_mass(v.current, interval);
        after += interval_mass(v.goal, interval);
    }
    std::fprintf(stderr, "vishist: goal over %zu view(s) on bins %d..%d of %zu (interval mass %.6g -> %.6g); wrote %s\n",
                 goal.views.size(), in.front(), in.back(), goal.goal.size(), before, after, o.output.c_str());
}

}  // namespace

void add_goal_command(CLI::App& app) {
    auto options = std::make_shared<GoalOptions>();
    CLI::App* cmd = app.add_subcommand("goal", "Make a goal histogram (docs/semantics.md, Goals): scale (or add to) the bins an interval meets");
    cmd->add_option("histogram", options->histogram, "Histogram JSON written by `vishist histogram`")->required();
    cmd->add_option("--interval", options->interval,
                    "Normalised value interval X0 X1 (0 <= X0 <= X1 <= 1); with --curve optional (default: the bins "
                    "the curve changes)")
        ->expected(2);
    CLI::Option* scale = cmd->add_option("--scale", options->scale, "goal_b = F * M_b on the interval's bins (F >= 0)");
    CLI::Option* add = cmd->add_option("--add", options->add, "goal_b = max(0, M_b + D) on the interval's bins");
    CLI::Option* curve = cmd->add_option("--curve", options->curve,
                                         "goal_b = f((b + 1/2) / B) * M_b on every bin, f piecewise linear through "
                                         "the (x, factor) points of FILE (JSON or CSV, docs/formats.md)");
    scale->excludes(add);
    curve->excludes(scale)->excludes(add);
    CLI::Option* view = cmd->add_option("--view", options->view, "Which view of the histogram file (index)")
                            ->capture_default_str();
    cmd->add_flag("--all-views", options->all_views,
                  "A multi-view goal: every view of the histogram file (histogram --views, sweep --json)");
    cmd->add_option("-o,--output", options->output, "Goal file to write (default: JSON to stdout)");
    cmd->callback([options, scale, add, view] {
        run_goal(*options, scale->count() > 0, add->count() > 0, view->count() > 0);
    });
}

}  // namespace vh::cli

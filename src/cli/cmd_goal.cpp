// `vishist goal`: a goal histogram (docs/semantics.md, Goals) from one view of a histogram file, scaled or shifted on an interval.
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
    int view = 0;
    std::string output;
};

void run_goal(const GoalOptions& o, bool has_scale, bool has_add) {
    if (has_scale == has_add) throw UsageError("goal: give exactly one of --scale F and --add D");
    const Interval interval{o.interval.at(0), o.interval.at(1)};
    validate(interval);
    const GoalAmount amount = has_scale ? GoalAmount{GoalKind::Scale, o.scale} : GoalAmount{GoalKind::Add, o.add};
    validate(amount);
    const HistogramRun run = read_histogram_json(o.histogram);
    if (run.views.empty()) throw InputError(o.histogram, "holds no views");
    if (o.view < 0 || o.view >= static_cast<int>(run.views.size()))
        throw UsageError("--view " + std::to_string(o.view) + " is out of range: " + o.histogram + " has " +
                         std::to_string(run.views.size()) + " view(s), 0 .. " + std::to_string(run.views.size() - 1));
    const ViewHistogram& h = run.views[static_cast<std::size_t>(o.view)];
    GoalFile goal;
    goal.current = h.visibility;
    goal.goal = make_goal(h.visibility, interval, amount);
    goal.interval = interval;
    goal.amount = amount;
    goal.view = h.view;
    goal.source = o.histogram;
    const HistogramSettings& s = run.settings;
    goal.settings = {{"bins", s.bins}, {"tf_entries", s.tf_entries}, {"step", s.step}, {"ray_spacing", s.ray_spacing},
                     {"interpolation", to_string(s.interpolation)}, {"tf", run.tf_source}, {"volume", run.volume_path}};
    if (o.output.empty()) {
        std::cout << to_json(goal).dump(1) << "\n";
        return;
    }
    write_goal_file(goal, o.output);
    const std::vector<int> bins = interval_bins(static_cast<int>(goal.goal.size()), interval);
    std::fprintf(stderr, "vishist: goal on bins %d..%d of %zu (interval mass %.6g -> %.6g); wrote %s\n", bins.front(),
                 bins.back(), goal.goal.size(), interval_mass(goal.current, interval), interval_mass(goal.goal, interval),
                 o.output.c_str());
}

}  // namespace

void add_goal_command(CLI::App& app) {
    auto options = std::make_shared<GoalOptions>();
    CLI::App* cmd = app.add_subcommand("goal", "Make a goal histogram (docs/semantics.md, Goals): scale (or add to) the bins an interval meets");
    cmd->add_option("histogram", options->histogram, "Histogram JSON written by `vishist histogram`")->required();
    cmd->add_option("--interval", options->interval, "Normalised value interval X0 X1 (0 <= X0 <= X1 <= 1)")
        ->expected(2)->required();
    CLI::Option* scale = cmd->add_option("--scale", options->scale, "goal_b = F * M_b on the interval's bins (F >= 0)");
    CLI::Option* add = cmd->add_option("--add", options->add, "goal_b = max(0, M_b + D) on the interval's bins");
    scale->excludes(add);
    cmd->add_option("--view", options->view, "Which view of the histogram file (index)")->capture_default_str();
    cmd->add_option("-o,--output", options->output, "Goal file to write (default: JSON to stdout)");
    cmd->callback([options, scale, add] { run_goal(*options, scale->count() > 0, add->count() > 0); });
}

}  // namespace vh::cli

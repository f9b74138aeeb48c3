// `vishist plot`: PNG charts of histogram JSON files (bar/line, overlaid) and of a TF over the data histogram.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/cli_common.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "image/charts.hpp"
#include "io/histogram_json.hpp"

namespace vh::cli {

namespace {

struct PlotCommonOptions {
    std::string output, title;
    std::vector<double> interval;
    std::vector<int> size{960, 540};
};

struct PlotHistogramOptions {
    PlotCommonOptions common;
    std::vector<std::string> files, labels;
    int view = 0;
    std::string field = "visibility", style = "bar";
    bool log = false;
};

struct PlotTfOptions {
    PlotCommonOptions common;
    std::string tf;
    VolumeOptions volume;
    int bins = 64;
    std::vector<double> range;
};

ChartOptions chart_options(const PlotCommonOptions& o) {
    ChartOptions c;
    c.width = o.size[0];
    c.height = o.size[1];
    c.title = o.title;
    if (!o.interval.empty()) {
        if (!(o.interval[0] <= o.interval[1])) throw UsageError("--interval X0 X1 needs X0 <= X1");
        c.interval = std::make_pair(o.interval[0], o.interval[1]);
    }
    return c;
}

void run_plot_histograms(const PlotHistogramOptions& o) {
    if (!o.labels.empty() && o.labels.size() != o.files.size())
        throw UsageError("--labels has " + std::to_string(o.labels.size()) + " names for " +
                         std::to_string(o.files.size()) + " files");
    std::vector<ChartSeries> series;
    for (std::size_t i = 0; i < o.files.size(); ++i) {
        const HistogramRun run = read_histogram_json(o.files[i]);
        if (o.view < 0 || o.view >= static_cast<int>(run.views.size()))
            throw InputError(o.files[i], "has no view " + std::to_string(o.view) + " (it has " +
                                             std::to_string(run.views.size()) + ")");
        const ViewHistogram& h = run.views[o.view];
        ChartSeries s;
        s.label = o.labels.empty() ? std::filesystem::path(o.files[i]).stem().string() : o.labels[i];
        if (o.field == "visibility") s.values = h.visibility;
        else if (o.field == "visibility_sum") s.values = h.visibility_sum;
        else s.values.assign(h.count.begin(), h.count.end());
        series.push_back(std::move(s));
    }
    ChartOptions c = chart_options(o.common);
    c.log_y = o.log;
    c.style = o.style == "line" ? ChartStyle::Line : ChartStyle::Bar;
    c.y_label = o.field == "visibility" ? "mean visibility" : o.field == "visibility_sum" ? "visibility sum" : "sample count";
    write_png(draw_histogram_chart(series, c), o.common.output);
    std::fprintf(stderr, "vishist: wrote %s\n", o.common.output.c_str());
}

void run_plot_tf(const PlotTfOptions& o) {
    TransferFunction tf = read_transfer_function(o.tf);
    std::vector<double> counts;
    double lo = 0.0, hi = 1.0;
    if (!o.volume.path.empty()) {
        const Volume volume = load_volume(o.volume);
        bind_reference_step(tf, volume.spacing);
        std::tie(lo, hi) = volume.min_max();
        if (!o.range.empty()) lo = o.range[0], hi = o.range[1];
        counts.assign(o.bins, 0.0);
        for (std::int64_t i = 0; i < volume.voxel_count(); ++i) {
            const double x = hi > lo ? (volume.value_at(i) - lo) / (hi - lo) : 0.0;
            if (x < 0.0 || x > 1.0) continue;
            counts[std::clamp(static_cast<int>(std::floor(x * o.bins)), 0, o.bins - 1)] += 1.0;
        }
    } else if (tf.data_space) {
        if (o.range.empty()) throw UsageError("a data-space TF needs --volume or --range LO HI");
    }
    if (!o.range.empty()) lo = o.range[0], hi = o.range[1];
    ChartOptions c = chart_options(o.common);
    c.y_label = "opacity";
    write_png(draw_tf_chart(tf, counts, lo, hi, c), o.common.output);
    std::fprintf(stderr, "vishist: wrote %s\n", o.common.output.c_str());
}

void add_common(CLI::App& cmd, PlotCommonOptions& o) {
    cmd.add_option("-o,--output", o.output, "PNG file to write")->required();
    cmd.add_option("--title", o.title, "Chart title");
    cmd.add_option("--interval", o.interval, "Mark the interval of interest X0 X1 (normalised values)")->expected(2);
    cmd.add_option("--size", o.size, "Chart W H in pixels")->expected(2)->check(CLI::Range(100, 8000))->capture_default_str();
}

}  // namespace

void add_plot_command(CLI::App& app) {
    CLI::App* plot = app.add_subcommand("plot", "Charts as PNG: histogram files, or a TF over the data histogram");
    plot->require_subcommand(1);

    auto h = std::make_shared<PlotHistogramOptions>();
    CLI::App* hist = plot->add_subcommand("histograms", "Bar or line chart of one or more histogram JSON files, overlaid");
    hist->add_option("files", h->files, "Histogram JSON files (from `histogram --json`, `sweep --json`, ...)")->required();
    hist->add_option("--labels", h->labels, "Legend names, comma separated (default: file names)")->delimiter(',');
    hist->add_option("--view", h->view, "Which view of each file")->capture_default_str();
    hist->add_option("--field", h->field, "What to plot")
        ->check(CLI::IsMember({"visibility", "visibility_sum", "count"}))->capture_default_str();
    hist->add_flag("--log", h->log, "Logarithmic y axis");
    hist->add_option("--style", h->style, "bar or line")->check(CLI::IsMember({"bar", "line"}))->capture_default_str();
    add_common(*hist, h->common);
    hist->callback([h] { run_plot_histograms(*h); });

    auto t = std::make_shared<PlotTfOptions>();
    CLI::App* tf = plot->add_subcommand("tf", "The TF's opacity curve over its colour band, the data histogram behind");
    tf->add_option("tf", t->tf, "Transfer function JSON")->required();
    tf->add_option("--volume", t->volume.path, "Volume whose value histogram is drawn behind the curve");
    tf->add_option("--bins", t->bins, "Bins of the data histogram")->check(CLI::Range(1, 4096))->capture_default_str();
    tf->add_option("--range", t->range, "Value range LO HI (default: the volume's min and max)")->expected(2);
    add_common(*tf, t->common);
    tf->callback([t] { run_plot_tf(*t); });
}

}  // namespace vh::cli

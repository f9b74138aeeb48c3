// The speed/accuracy trade (docs/accuracy.md): error of M against a converged reference and time per histogram for
// each setting users trade, on several shared datasets; writes a CSV, a markdown table and the Pareto front as PNG.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/distance.hpp"
#include "cl/cl_runtime.hpp"
#include "image/color_map.hpp"
#include "image/image.hpp"
#include "io/histogram_json.hpp"
#include "io/volume_reader.hpp"
#include "render/histogram_engine.hpp"

namespace {

using namespace vh;

struct Setting {
    std::string name;
    HistogramSettings settings;
    bool float_precision = false;
};

struct Row {
    std::string dataset, setting;
    int bins = 0;
    double emd = 0, max_relative = 0, ms = 0, msamples_per_s = 0;
};

TfTable study_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha.push_back(std::clamp(0.01 * x + 0.3 * std::exp(-std::pow((x - 0.55) / 0.12, 2)) +
                                          (x > 0.8 ? 0.5 : 0.0), 0.0, 1.0));
    }
    return tf;
}

// M scales with the step (a sample's opacity is ~ step * alpha), so M / step is what converges; both errors compare
// step-normalised means. Relative error over bins holding at least 0.1% of the reference's samples.
double max_relative_error(const ViewHistogram& h, double step, const ViewHistogram& ref, double ref_step) {
    std::uint64_t total = 0;
    for (auto c : ref.count) total += c;
    double worst = 0;
    for (std::size_t b = 0; b < ref.count.size(); ++b)
        if (ref.count[b] >= 1e-3 * total && ref.visibility[b] > 0) {
            const double expected = ref.visibility[b] / ref_step;
            worst = std::max(worst, std::abs(h.visibility[b] / step - expected) / expected);
        }
    return worst;
}

// EMD of where the visibility goes: the shares S_b / sum S of both histograms (unit mass; partial matching would
// call any histogram lying below the reference a perfect match). On M itself the EMD is dominated by sparse bins
// whose mean is the noise of a handful of samples, so M's error is given per bin over the well-sampled bins.
double shape_emd(const std::vector<double>& a, const std::vector<double>& b) {
    double sa = 0, sb = 0;
    for (double v : a) sa += v;
    for (double v : b) sb += v;
    std::vector<double> na(a.size()), nb(b.size());
    for (std::size_t i = 0; i < a.size(); ++i) na[i] = sa > 0 ? a[i] / sa : 0, nb[i] = sb > 0 ? b[i] / sb : 0;
    return emd(na, nb);
}

// Median of `runs` timed computations (after one warm-up).
std::pair<ViewHistogram, double> timed(HistogramEngine& engine, const TfTable& tf, const HistogramSettings& s,
                                       const View& view, int runs) {
    ViewHistogram h = engine.compute(tf, s, {view}).front();
    std::vector<double> ms;
    for (int r = 0; r < runs; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        h = engine.compute(tf, s, {view}).front();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return {h, ms[ms.size() / 2]};
}

void draw_pareto(const std::vector<Row>& rows, const std::string& path) {
    const int width = 1100, height = 760, left = 90, right = 330, top = 50, bottom = 80;
    RgbImage image(width, height, {1, 1, 1});
    double min_ms = 1e30, max_ms = 0, min_err = 1e30, max_err = 0;
    for (const Row& r : rows) {
        if (r.emd <= 0) continue;
        min_ms = std::min(min_ms, r.ms), max_ms = std::max(max_ms, r.ms);
        min_err = std::min(min_err, r.emd), max_err = std::max(max_err, r.emd);
    }
    const double lx0 = std::floor(std::log10(min_ms)), lx1 = std::ceil(std::log10(max_ms));
    const double ly0 = std::floor(std::log10(min_err)), ly1 = std::ceil(std::log10(max_err));
    auto px = [&](double ms) { return left + (std::log10(ms) - lx0) / (lx1 - lx0) * (width - left - right); };
    auto py = [&](double e) { return height - bottom - (std::log10(e) - ly0) / (ly1 - ly0) * (height - top - bottom); };
    const Rgb grid{0.85f, 0.85f, 0.85f}, ink{0.1f, 0.1f, 0.1f};
    for (double d = lx0; d <= lx1; d += 1) {
        image.draw_line(px(std::pow(10, d)), top, px(std::pow(10, d)), height - bottom, grid);
        image.draw_text(static_cast<int>(px(std::pow(10, d))), height - bottom + 22, "1e" + std::to_string(int(d)) + " ms", 14, ink, TextAlign::Center);
    }
    for (double d = ly0; d <= ly1; d += 1) {
        image.draw_line(left, py(std::pow(10, d)), width - right, py(std::pow(10, d)), grid);
        image.draw_text(left - 8, static_cast<int>(py(std::pow(10, d))) + 5, "1e" + std::to_string(int(d)), 14, ink, TextAlign::Right);
    }
    image.draw_text(left, 30, "Speed/accuracy: EMD (visibility shares) to the converged reference vs time per histogram", 18, ink);
    image.draw_text((left + width - right) / 2, height - 25, "time per histogram (ms)", 16, ink, TextAlign::Center);
    image.draw_text(10, top - 10, "EMD (bins)", 14, ink);
    image.draw_text(width - right + 20, top, "32 bins; lines: Pareto fronts", 13, ink);
    std::map<std::string, int> dataset_index;
    for (const Row& r : rows) dataset_index.emplace(r.dataset, static_cast<int>(dataset_index.size()));
    for (const auto& [dataset, index] : dataset_index) {
        std::vector<const Row*> pts;
        for (const Row& r : rows)
            if (r.dataset == dataset && r.emd > 0 && r.bins == 32) pts.push_back(&r);
        std::sort(pts.begin(), pts.end(), [](const Row* a, const Row* b) { return a->ms < b->ms; });
        const Rgb color = series_color(index);
        // Pareto front: points no other point beats on both time and error.
        double best = 1e300;
        const Row* previous = nullptr;
        for (const Row* p : pts) {
            image.fill_disc(px(p->ms), py(p->emd), 4.5, color);
            image.draw_text(static_cast<int>(px(p->ms)) + 7, static_cast<int>(py(p->emd)) - 4, p->setting, 11, scale(color, 0.8));
            if (p->emd < best) {
                if (previous) image.draw_line(px(previous->ms), py(previous->emd), px(p->ms), py(p->emd), color, 2.0);
                best = p->emd;
                previous = p;
            }
        }
        const int ly = top + 30 + 24 * index;
        image.fill_disc(width - right + 30, ly - 5, 6, color);
        image.draw_text(width - right + 45, ly, dataset, 14, ink);
    }
    write_png(image, path);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        std::string out_dir = argc > 1 ? argv[1] : "docs";
        std::vector<std::string> datasets = {"neghip/neghip.nhdr", "headsq_quarter_mri/headsq_quarter.nhdr",
                                             "engine/engine.nhdr"};
        if (argc > 2) {
            datasets.clear();
            std::stringstream list(argv[2]);
            for (std::string item; std::getline(list, item, ',');) datasets.push_back(item);
        }
        ClRuntime runtime;
        std::fprintf(stderr, "device: %s\n", runtime.description().c_str());
        const View view{30, 20};
        std::vector<Setting> settings_list;
        auto add = [&](const std::string& name, auto change, bool float_precision = false) {
            Setting s{name, {}, float_precision};
            change(s.settings);
            settings_list.push_back(s);
        };
        for (double step : {0.25, 0.5, 1.0, 2.0, 4.0}) add("step " + std::to_string(step).substr(0, 4), [=](auto& s) { s.step = step; });
        for (double rs : {0.5, 2.0, 4.0}) add("rays " + std::to_string(rs).substr(0, 3), [=](auto& s) { s.ray_spacing = rs; });
        add("nearest", [](auto& s) { s.interpolation = Interpolation::Nearest; });
        for (double ert : {1e-3, 1e-2, 0.05}) add("ert " + std::to_string(ert).substr(0, 5), [=](auto& s) { s.ert = ert; });
        add("float", [](auto&) {}, true);
        add("interactive", [](auto& s) { s.step = 2; s.ray_spacing = 2; s.ert = 0.01; });
        add("final", [](auto& s) { s.step = 0.5; s.ray_spacing = 0.5; });
        add("balanced", [](auto& s) { s.step = 0.5; s.ray_spacing = 2; });
        add("fine step", [](auto& s) { s.step = 0.25; s.ray_spacing = 2; });
        std::vector<Row> rows;
        for (const std::string& name : datasets) {
            const Volume volume = read_volume(std::string(VISHIST_SHARED_DATA) + "/" + name);
            const std::string short_name = name.substr(0, name.find('/'));
            HistogramEngine engine(runtime, volume);
            KernelConfig float_config = engine.config();
            float_config.double_accumulation = false;
            HistogramEngine float_engine(runtime, volume, float_config);
            for (int bins : {32, 256}) {
                HistogramSettings reference_settings;
                reference_settings.step = 0.125;
                reference_settings.ray_spacing = 0.25;
                reference_settings.bins = bins;
                const TfTable tf = study_tf(reference_settings.tf_entries);
                const auto t0 = std::chrono::steady_clock::now();
                const ViewHistogram reference = engine.compute(tf, reference_settings, {view}).front();
                std::fprintf(stderr, "%s: reference (%d bins) in %.1f s\n", short_name.c_str(), bins,
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
                for (Setting setting : settings_list) {
                    if (bins == 256 && setting.name != "step 1.00" && setting.name != "nearest") continue;
                    setting.settings.bins = bins;
                    HistogramEngine& e = setting.float_precision ? float_engine : engine;
                    const auto [h, ms] = timed(e, tf, setting.settings, view, 3);
                    Row row{short_name, setting.name == "step 1.00" ? "default" : setting.name, bins};
                    row.emd = shape_emd(h.visibility_sum, reference.visibility_sum);
                    row.max_relative = max_relative_error(h, setting.settings.step, reference, reference_settings.step);
                    row.ms = ms;
                    row.msamples_per_s = e.last_timing().samples / (e.last_timing().kernel_ms * 1e3);
                    rows.push_back(row);
                    std::fprintf(stderr, "  %-12s bins %3d  emd %.3e  max rel %.3e  %8.2f ms  %.1f Msamples/s\n",
                                 row.setting.c_str(), bins, row.emd, row.max_relative, row.ms, row.msamples_per_s);
                }
            }
        }
        std::ostringstream csv, md;
        csv << "dataset,setting,bins,emd_of_s_shares,max_relative_error_of_m,ms_per_histogram,msamples_per_s\n";
        md << "| dataset | setting | bins | EMD of S shares (bins) | max rel. error of M per bin | ms / histogram | M samples/s |\n"
              "|---|---|---|---|---|---|---|\n";
        char line[512];
        for (const Row& r : rows) {
            std::snprintf(line, sizeof line, "%s,%s,%d,%.6g,%.6g,%.4g,%.4g\n", r.dataset.c_str(), r.setting.c_str(), r.bins,
                          r.emd, r.max_relative, r.ms, r.msamples_per_s);
            csv << line;
            std::snprintf(line, sizeof line, "| %s | %s | %d | %.3g | %.3g | %.1f | %.1f |\n", r.dataset.c_str(),
                          r.setting.c_str(), r.bins, r.emd, r.max_relative, r.ms, r.msamples_per_s);
            md << line;
        }
        write_text_atomically(out_dir + "/accuracy.csv", csv.str());
        write_text_atomically(out_dir + "/accuracy_table.md", md.str());
        draw_pareto(rows, out_dir + "/images/accuracy_pareto.png");
        std::fprintf(stderr, "wrote %s/accuracy.csv, accuracy_table.md, images/accuracy_pareto.png\n", out_dir.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "accuracy_study: error: %s\n", e.what());
        return 1;
    }
    return 0;
}

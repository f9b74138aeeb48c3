// Example of the installed C++ API: load a volume, histograms of a sweep, TF edits through the run cache, a render,
// a goal and a short search. Usage: histogram_example VOLUME [TF.json]
#include <chrono>
#include <cstdio>

#include <vishist/vishist.hpp>

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s VOLUME [TF.json]\n", argv[0]);
        return 2;
    }
    try {
        for (const vishist::Device& d : vishist::devices()) std::printf("device: %s (%s)\n", d.description().c_str(), d.type.c_str());
        vishist::Session session(vishist::Volume::load(argv[1]));
        const vishist::TransferFunction tf =
            argc > 2 ? vishist::TransferFunction::load(argv[2]) : vishist::TransferFunction::ramp();

        vishist::HistogramSettings settings;  // the CLI's defaults: 32 bins, 256 TF entries, step 1, ...
        const vishist::HistogramResult sweep = session.histogram(tf, vishist::view_sweep(8), settings);
        std::printf("8 views, image %dx%d, %d samples/ray, %.1f ms\n", sweep.image_width, sweep.image_height,
                    sweep.samples_per_ray, sweep.compute_ms);
        const std::vector<double>& m = sweep.views.front().visibility;
        for (std::size_t b = 0; b < m.size(); ++b) std::printf("bin %2zu  M = %.6f\n", b, m[b]);

        // Editing the TF: with the run cache each new TF re-evaluates from the cached runs of the view.
        settings.run_cache = true;
        vishist::TransferFunction edited = tf;
        for (int i = 0; i < 5; ++i) {
            for (auto& p : edited.opacity) p.alpha *= 0.8;
            const auto t0 = std::chrono::steady_clock::now();
            const vishist::HistogramResult h = session.histogram(edited, {{0.0, 0.0}}, settings);
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            std::printf("edit %d: %.2f ms, distance to the start %.6f\n", i, ms,
                        vishist::distance(h.views[0].visibility, m, "emd"));
        }

        const vishist::Image image = session.render(tf, {30.0, 20.0}, std::make_pair(128, 128));
        double opacity = 0.0;
        for (std::size_t p = 0; p < image.rgba.size() / 4; ++p) opacity += image.rgba[4 * p + 3];
        std::printf("render %dx%d, mean opacity %.4f\n", image.width, image.height, opacity / (image.rgba.size() / 4));

        vishist::OptimizeRequest request;
        request.start = tf;
        request.interval = {0.5, 1.0};
        request.scale = 2.0;
        request.population = 8;
        request.excluded = 2;
        request.generations = 3;
        request.settings.ray_spacing = 2.0;
        const vishist::OptimizeResult result = session.optimize(request, [](std::uint64_t done, std::uint64_t total) {
            std::printf("optimize: %llu/%llu\n", static_cast<unsigned long long>(done),
                        static_cast<unsigned long long>(total));
            return true;
        });
        std::printf("optimize: distance %.6f -> %.6f in %llu evaluations\n", result.start_distance,
                    result.result_distance, static_cast<unsigned long long>(result.evaluations));
    } catch (const vishist::Error& e) {
        std::fprintf(stderr, "histogram_example: error: %s\n", e.what());
        return 1;
    }
    return 0;
}

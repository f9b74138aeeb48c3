// Double-precision, sample-by-sample implementation of the visibility histogram (docs/semantics.md).
#include "render/cpu_reference.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "core/error.hpp"
#include "render/view_geometry.hpp"

namespace vh {

namespace {

// Continuous voxel coordinate of world coordinate p along one axis; voxel centres are integers.
double voxel_coordinate(double p, std::int64_t n, double spacing) { return (p + n * spacing / 2.0) / spacing - 0.5; }

}  // namespace

double reference_sample(const Volume& volume, double px, double py, double pz, Interpolation interpolation) {
    const double c[3] = {voxel_coordinate(px, volume.dims[0], volume.spacing[0]),
                         voxel_coordinate(py, volume.dims[1], volume.spacing[1]),
                         voxel_coordinate(pz, volume.dims[2], volume.spacing[2])};
    if (interpolation == Interpolation::Nearest) {
        std::int64_t idx[3];
        for (int a = 0; a < 3; ++a)
            idx[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(c[a] + 0.5)), 0, volume.dims[a] - 1);
        return volume.value(idx[0], idx[1], idx[2]);
    }
    std::int64_t i0[3], i1[3];
    double w[3];
    for (int a = 0; a < 3; ++a) {
        const double cc = std::clamp(c[a], 0.0, static_cast<double>(volume.dims[a] - 1));
        i0[a] = static_cast<std::int64_t>(std::floor(cc));
        i1[a] = std::min(i0[a] + 1, volume.dims[a] - 1);
        w[a] = cc - static_cast<double>(i0[a]);
    }
    double result = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const bool hx = corner & 1, hy = corner & 2, hz = corner & 4;
        const double weight = (hx ? w[0] : 1 - w[0]) * (hy ? w[1] : 1 - w[1]) * (hz ? w[2] : 1 - w[2]);
        if (weight != 0.0)
            result += weight * volume.value(hx ? i1[0] : i0[0], hy ? i1[1] : i0[1], hz ? i1[2] : i0[2]);
    }
    return result;
}

double corrected_opacity(double alpha, double step_ratio) {
    if (alpha <= 0.0) return 0.0;
    if (alpha >= 1.0) return 1.0;
    return -std::expm1(step_ratio * std::log1p(-alpha));
}

std::vector<double> corrected_tf_pairs(const TfTable& tf, double step_ratio) {
    std::vector<double> pairs(tf.alpha.size() * 2);
    for (std::size_t i = 0; i < tf.alpha.size(); ++i) {
        const double a = corrected_opacity(tf.alpha[i], step_ratio);
        pairs[2 * i] = a;
        // 1 - a, exactly (1-alpha)^ratio: computed directly so it keeps its relative precision near a = 1.
        pairs[2 * i + 1] = tf.alpha[i] >= 1.0 ? 0.0 : std::exp(step_ratio * std::log1p(-tf.alpha[i]));
    }
    return pairs;
}

std::pair<double, double> value_range(const Volume& volume, const HistogramSettings& settings) {
    return settings.range ? *settings.range : volume.min_max();
}

ViewHistogram reference_histogram(const Volume& volume, const TfTable& tf, const HistogramSettings& settings,
                                  const View& view, int view_index, int threads) {
    validate(settings);
    if (tf.entries != settings.tf_entries)
        throw UsageError("TF table has " + std::to_string(tf.entries) + " entries, settings ask for " +
                         std::to_string(settings.tf_entries));
    const ViewGeometry g = make_view_geometry(volume, view, settings.step, settings.ray_spacing);
    const auto [lo, hi] = value_range(volume, settings);
    const int bins = settings.bins, entries = settings.tf_entries;

    // Rows of rays are split into fixed chunks whose partial sums are added in chunk order, so the result does not
    // depend on the number of threads.
    struct Partial {
        std::vector<double> sum;
        std::vector<std::uint64_t> count;
        double opacity = 0.0;
        std::uint64_t terminated = 0;
    };
    const int chunk_rows = 8;
    const int chunks = (g.height + chunk_rows - 1) / chunk_rows;
    std::vector<Partial> partials(chunks);

    auto run_chunk = [&](int chunk) {
        Partial& part = partials[chunk];
        part.sum.assign(bins, 0.0);
        part.count.assign(bins, 0);
        for (int b = chunk * chunk_rows; b < std::min(g.height, (chunk + 1) * chunk_rows); ++b) {
            for (int a = 0; a < g.width; ++a) {
                double transmittance = 1.0;
                bool terminated = false;
                for (int k = 0; k < g.samples_per_ray; ++k) {
                    const glm::dvec3 p = g.sample_position(a, b, k);
                    if (!g.inside_box(p)) continue;
                    const double f = reference_sample(volume, p.x, p.y, p.z, settings.interpolation);
                    const double t = hi > lo ? (f - lo) * bins / (hi - lo) : 0.0;
                    const int bin = std::clamp(static_cast<int>(std::floor(t)), 0, bins - 1);
                    part.count[bin] += 1;
                    if (terminated) continue;
                    if (settings.ert > 0.0 && transmittance < settings.ert) {
                        terminated = true;
                        continue;
                    }
                    const double te = hi > lo ? (f - lo) * entries / (hi - lo) : 0.0;
                    const int entry = std::clamp(static_cast<int>(std::floor(te)), 0, entries - 1);
                    int row = 0;
                    if (tf.row_kind == TfRows::PerSlice) row = std::min(k, tf.rows - 1);
                    if (tf.row_kind == TfRows::PerView) row = std::min(view_index, tf.rows - 1);
                    const double alpha = corrected_opacity(tf.at(row, entry), settings.step);
                    const double visibility = transmittance * alpha;
                    part.sum[bin] += visibility;
                    transmittance *= 1.0 - alpha;
                }
                part.opacity += 1.0 - transmittance;
                part.terminated += terminated ? 1 : 0;
            }
        }
    };

    const int workers = std::max(1, std::min(threads, chunks));
    std::vector<std::thread> pool;
    for (int w = 0; w < workers; ++w)
        pool.emplace_back([&, w] {
            for (int c = w; c < chunks; c += workers) run_chunk(c);
        });
    for (auto& t : pool) t.join();

    ViewHistogram out;
    out.view = view;
    out.visibility_sum.assign(bins, 0.0);
    out.count.assign(bins, 0);
    for (const Partial& part : partials) {
        for (int b = 0; b < bins; ++b) {
            out.visibility_sum[b] += part.sum[b];
            out.count[b] += part.count[b];
        }
        out.ray_opacity_sum += part.opacity;
        out.terminated_rays += part.terminated;
    }
    out.ert_bound = settings.ert * static_cast<double>(out.terminated_rays);
    finish_means(out);
    return out;
}

}  // namespace vh

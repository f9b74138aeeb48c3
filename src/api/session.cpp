// The session: one volume on one device; histograms, renders and searches reuse its engines and run caches.
#include <vishist/session.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "api/api_guard.hpp"
#include "api/conversions.hpp"
#include "api/run_cache_pool.hpp"

namespace vishist {

using detail::from_internal;
using detail::guarded;
using detail::to_internal;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The most device memory the per-view run caches take (and at most a quarter of the device's).
constexpr std::uint64_t kRunCacheBudget = std::uint64_t{4} << 30;

// Thrown through the engine and search code by a progress callback that returned false.
struct CancelRequest {};

}  // namespace

struct Session::Impl {
    Volume volume;
    const vh::Volume& host;
    vh::ClRuntime runtime;
    std::shared_ptr<const vh::DeviceVolume> device_volume;  // the one device copy every engine and renderer uses
    vh::HistogramEngine engine;  // double accumulation, full march (the CLI's defaults)
    // The other accumulations and marches a plan asks for, by (double accumulation, adaptive march), made on first
    // use; [1][0] is `engine`.
    std::unique_ptr<vh::HistogramEngine> engines[2][2];
    std::unique_ptr<vh::VolumeRenderer> renderer[2];    // [double, float]
    detail::RunCachePool pool;
    std::mutex mutex;  // one call at a time: the runtime's queue and program cache are not thread-safe

    static vh::KernelConfig config_for(const vh::ClRuntime& runtime, bool double_accumulation) {
        vh::KernelConfig config = vh::device_kernel_config(runtime.info().type);
        config.double_accumulation = double_accumulation;
        return config;
    }

    Impl(Volume v, const std::optional<std::string>& device)
        : volume(std::move(v)), host(volume.impl()->volume), runtime(device),
          device_volume(vh::upload_volume(runtime, host)), engine(device_volume, config_for(runtime, true)),
          pool(device_volume, config_for(runtime, true), Session::run_cache_capacity(),
               std::min<std::uint64_t>(runtime.info().global_memory / 4, kRunCacheBudget)) {}

    vh::HistogramEngine& engine_for(Precision precision) {
        return engine_for(vh::plan_kernel_config(runtime.info(), to_internal(HistogramSettings{.precision = precision})));
    }
    // The engine of a plan's configuration (its accumulation and march).
    vh::HistogramEngine& engine_for(const vh::KernelConfig& config) {
        const int d = config.double_accumulation ? 1 : 0, a = config.adaptive_march ? 1 : 0;
        if (d == 1 && a == 0) return engine;
        if (!engines[d][a]) engines[d][a] = std::make_unique<vh::HistogramEngine>(device_volume, config);
        return *engines[d][a];
    }

    // The plan of a request of `views` views and `tfs` TFs (render/plan.hpp), as the CLI makes it.
    vh::HistogramPlan plan(const vh::HistogramSettings& settings, const vh::TfTable& table, std::size_t views,
                           std::size_t tfs, bool progress) {
        vh::HistogramRequest request;
        request.volume = &host;
        request.runtime = &runtime;
        request.settings = settings;
        request.views = views;
        request.tfs = tfs;
        request.tf_per_view_or_slice = table.rows != 1;
        request.progress = progress;
        return vh::plan_histogram(request);
    }

    vh::TfTable table_for(const TransferFunction& tf, const vh::HistogramSettings& settings) {
        const auto [lo, hi] = engine.value_range(settings);
        return vh::sample_table(to_internal(tf), settings.tf_entries, lo, hi);
    }
};

Session::Session(Volume volume, const std::optional<std::string>& device)
    : impl_(guarded([&] { return std::make_unique<Impl>(std::move(volume), device); })) {}
Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

const Volume& Session::volume() const { return impl_->volume; }

Device Session::device() const {
    const vh::DeviceInfo& d = impl_->runtime.info();
    return {d.platform, d.name, d.type, d.version, d.compute_units, d.global_memory, d.local_memory, d.fp64};
}

std::size_t Session::cached_views() const { return impl_->pool.size(); }

HistogramResult Session::histogram(const TransferFunction& tf, const std::vector<View>& views,
                                   const HistogramSettings& settings, const ProgressFn& progress) {
    return guarded([&] {
        std::lock_guard lock(impl_->mutex);
        Impl& s = *impl_;
        const vh::HistogramSettings internal = to_internal(settings);
        if (views.empty()) throw vh::UsageError("histogram: give at least one view");
        const vh::TfTable table = s.table_for(tf, internal);
        std::vector<vh::View> vs;
        for (const View& v : views) vs.push_back(to_internal(v));
        const auto t0 = Clock::now();
        std::vector<vh::ViewHistogram> out;
        auto report = [&](std::size_t done) {
            if (progress && !progress(done, vs.size())) throw Cancelled("cancelled after " + std::to_string(done) +
                                                                        " of " + std::to_string(vs.size()) + " views");
        };
        const vh::HistogramPlan plan = s.plan(internal, table, vs.size(), 1, static_cast<bool>(progress));
        if (plan.route == vh::HistogramPlan::Route::RunCache) {
            for (const vh::View& v : vs) {
                out.push_back(s.pool.engine_for(v).compute_many({table}, internal, v).front());
                s.pool.trim();
                report(out.size());
            }
        } else if (plan.route == vh::HistogramPlan::Route::Slabs) {
            // Depth slabs, as `vishist histogram --slabs K` runs them (the session's device copy stays).
            vh::HistogramSettings ranged = internal;
            ranged.range = s.engine.value_range(internal);
            vh::CallbackProgress sink([&](std::uint64_t done, std::uint64_t total) {
                if (progress && !progress(done, total)) throw CancelRequest{};
            });
            try {
                out = vh::compute_in_slabs(s.runtime, s.host, plan.config, table, ranged, vs, plan.slabs,
                                           vh::SlabMode::Carry, progress ? &sink : nullptr)
                          .views;
            } catch (const CancelRequest&) {
                throw Cancelled("histogram cancelled");
            }
        } else {
            vh::HistogramEngine& engine = s.engine_for(plan.config);
            const std::size_t block = plan.views_per_block ? plan.views_per_block : vs.size();
            for (std::size_t first = 0; first < vs.size(); first += block) {
                const std::vector<vh::View> part(vs.begin() + first, vs.begin() + std::min(vs.size(), first + block));
                for (vh::ViewHistogram& h : engine.compute(table, internal, part)) out.push_back(std::move(h));
                report(out.size());
            }
        }
        HistogramResult r;
        r.compute_ms = ms_since(t0);
        vh::HistogramRun run = vh::make_histogram_run(s.host, internal, s.engine.value_range(internal),
                                                      s.runtime.description(), tf.source, std::move(out));
        r.plan = plan.to_json().dump();
        for (const vh::ViewHistogram& h : run.views) r.views.push_back(from_internal(h));
        r.settings = settings;
        r.range = run.range;
        r.image_width = run.image_width;
        r.image_height = run.image_height;
        r.samples_per_ray = run.samples_per_ray;
        r.device = run.device;
        r.tf_source = run.tf_source;
        r.volume = run.volume_path;
        r.volume_dims = run.dims;
        r.volume_spacing = run.spacing;
        r.voxel_type = run.voxel_type;
        return r;
    });
}

std::vector<Histogram> Session::histograms(const std::vector<TransferFunction>& tfs, const View& view,
                                           const HistogramSettings& settings) {
    return guarded([&] {
        std::lock_guard lock(impl_->mutex);
        Impl& s = *impl_;
        const vh::HistogramSettings internal = to_internal(settings);
        std::vector<vh::TfTable> tables;
        for (const TransferFunction& tf : tfs) tables.push_back(s.table_for(tf, internal));
        std::vector<Histogram> out;
        if (tables.empty()) return out;
        const vh::View v = to_internal(view);
        const vh::HistogramPlan plan = s.plan(internal, tables.front(), 1, tables.size(), false);
        if (plan.route == vh::HistogramPlan::Route::Slabs)
            throw vh::UsageError("histograms: many TFs run on the whole volume (give slabs = 1)");
        if (plan.route == vh::HistogramPlan::Route::RunCache) {
            for (const vh::ViewHistogram& h : s.pool.engine_for(v).compute_many(tables, internal, v))
                out.push_back(from_internal(h));
            s.pool.trim();
        } else {
            vh::HistogramEngine& engine = s.engine_for(plan.config);
            for (const vh::TfTable& t : tables) out.push_back(from_internal(engine.compute(t, internal, {v}).front()));
        }
        return out;
    });
}

Image Session::render(const TransferFunction& tf, const View& view, std::optional<std::pair<int, int>> size,
                      const RenderSettings& settings) {
    return guarded([&] {
        std::lock_guard lock(impl_->mutex);
        Impl& s = *impl_;
        const vh::RenderSettings internal = to_internal(settings, size);
        const vh::TransferFunction itf = to_internal(tf);
        const int which = settings.precision == Precision::Double ? 0 : 1;
        if (!s.renderer[which])
            s.renderer[which] = std::make_unique<vh::VolumeRenderer>(s.device_volume, which == 0);
        vh::VolumeRenderer& renderer = *s.renderer[which];
        const vh::RgbImage over = renderer.render(itf, internal, to_internal(view));
        // Compositing is linear in the background: C = C_0 + T * background. A second image over another background
        // gives the remaining transmittance T, hence A = 1 - T, without a kernel of its own.
        vh::RenderSettings other = internal;
        const double b0 = internal.background[0], b1 = b0 < 0.5 ? 1.0 : 0.0;
        other.background = {b1, b1, b1};
        const vh::RgbImage under = renderer.render(itf, other, to_internal(view));
        Image image;
        image.width = over.width();
        image.height = over.height();
        const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
        image.rgba.resize(4 * pixels);
        for (std::size_t p = 0; p < pixels; ++p) {
            for (int c = 0; c < 3; ++c) image.rgba[4 * p + c] = over.data()[3 * p + c];
            const double t = (under.data()[3 * p] - over.data()[3 * p]) / (b1 - b0);
            image.rgba[4 * p + 3] = static_cast<float>(std::clamp(1.0 - t, 0.0, 1.0));
        }
        return image;
    });
}

OptimizeResult Session::optimize(const OptimizeRequest& r, const ProgressFn& progress) {
    return guarded([&] {
        std::lock_guard lock(impl_->mutex);
        Impl& s = *impl_;
        vh::SearchRequest q;
        q.method = vh::parse_search_method(r.method);
        q.ga.population = r.population;
        q.ga.generations = r.generations;
        q.ga.excluded = r.excluded;
        q.ga.elite = r.elite;
        q.ga.intervals = r.intervals;
        q.ga.p_c = r.p_c;
        q.ga.p_m = r.p_m;
        q.ga.random_share = r.random_share;
        q.ga.seed = r.seed;
        vh::parse_metric(r.metric, q.ga.metric);
        if (r.factor) {
            if (q.method != vh::SearchMethod::Heuristic) throw vh::UsageError("--factor belongs to --method heuristic");
            q.heuristic_factor = *r.factor;
        }
        q.interval = {r.interval.x0, r.interval.x1};
        if (r.goal) {
            if (r.scale || r.add) throw vh::UsageError("a given goal takes no scale or add");
            q.goal = *r.goal;
        } else {
            if (r.scale.has_value() == r.add.has_value())
                throw vh::UsageError("with an interval give exactly one of scale F and add D");
            q.amount = r.scale ? vh::GoalAmount{vh::GoalKind::Scale, *r.scale, {}}
                               : vh::GoalAmount{vh::GoalKind::Add, *r.add, {}};
            vh::validate(q.amount);
        }
        vh::validate(q.interval);
        q.view = to_internal(r.view);
        q.settings = to_internal(r.settings);
        if (q.settings.slabs != 1) throw vh::UsageError("optimize runs on the whole volume (slabs = 1)");
        if (q.method == vh::SearchMethod::Genetic) vh::validate(q.ga, q.settings.tf_entries);
        q.start = s.table_for(r.start, q.settings);
        if (q.method == vh::SearchMethod::Gradient) {
            // The knots start from the start's control points in normalised space, as `vishist optimize` starts them.
            vh::TransferFunction points = to_internal(r.start);
            const auto [lo, hi] = s.engine.value_range(q.settings);
            if (points.data_space)
                for (vh::OpacityPoint& p : points.opacity) p.x = hi > lo ? std::clamp((p.x - lo) / (hi - lo), 0.0, 1.0) : 0.0;
            points.data_space = false;
            points.color.clear();
            q.start_points = std::move(points);
        }
        q.progress = [&](std::uint64_t done, std::uint64_t total) {
            if (progress && !progress(done, total)) throw CancelRequest{};
        };
        // Double precision searches run on the view's pooled engine, so a later run_cache histogram of the same
        // view finds its cache (the cache is deterministic: the results equal a fresh engine's).
        vh::HistogramEngine& engine =
            r.settings.precision == Precision::Double ? s.pool.engine_for(q.view) : s.engine_for(Precision::Float);
        vh::SearchOutcome out;
        try {
            out = vh::run_search(engine, q);
        } catch (const CancelRequest&) {
            throw Cancelled("optimize cancelled");
        }
        OptimizeResult res;
        res.table = out.result.alpha;
        res.entries = out.result.entries;
        res.rows = out.result.rows;
        res.rows_are = out.result.row_kind == vh::TfRows::PerSlice ? "slice" : "single";
        res.start_histogram = out.start_histogram;
        res.goal = out.goal;
        res.result_histogram = out.result_histogram;
        res.start_distance = out.start_distance;
        res.result_distance = out.result_distance;
        res.increase_asked = out.increase_asked;
        res.increase_reached = out.increase_reached;
        res.evaluations = out.evaluations;
        res.wall_seconds = out.wall_seconds;
        if (out.gradient) {
            TransferFunction result = from_internal(out.gradient->tf);
            result.color = r.start.color;
            const auto [lo, hi] = s.engine.value_range(q.settings);
            if (r.start.data_space)
                for (ColorPoint& c : result.color) c.x = hi > lo ? std::clamp((c.x - lo) / (hi - lo), 0.0, 1.0) : 0.0;
            result.data_space = false;
            res.tf = std::move(result);
        }
        vh::SearchReport report = vh::make_report(q, out, engine);
        report.extra["device"] = s.runtime.description();
        res.report_json = vh::to_json(report).dump(1) + "\n";
        s.pool.trim();
        return res;
    });
}

}  // namespace vishist

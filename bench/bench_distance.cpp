// Benchmarks of the EMD solvers (fast paths, simplex with NW/Vogel start) and a side-by-side with OpenCV's cv::EMD.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "analysis/distance.hpp"

#ifdef VISHIST_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace {

struct Pair {
    std::vector<double> a, b;
};

// Random histograms as TF search makes them: ~30% zero bins, totals differing by `ratio` (1 = equal mass).
std::vector<Pair> make_pairs(int n, double ratio, int count, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Pair> out(count);
    for (Pair& p : out) {
        p.a.resize(n);
        p.b.resize(n);
        for (int i = 0; i < n; ++i) {
            p.a[i] = u(rng) < 0.3 ? 0.0 : u(rng);
            p.b[i] = u(rng) < 0.3 ? 0.0 : u(rng);
        }
        p.a[0] += 1e-3;
        p.b[n - 1] += 1e-3;
        double ta = 0, tb = 0;
        for (int i = 0; i < n; ++i) {
            ta += p.a[i];
            tb += p.b[i];
        }
        for (double& x : p.b) x *= ratio * ta / tb;
    }
    return out;
}

void report(benchmark::State& state) {
    state.counters["us_per_call"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_FastEqualMass(benchmark::State& state) {
    const auto pairs = make_pairs(static_cast<int>(state.range(0)), 1.0, 16, 1);
    std::size_t k = 0;
    for (auto _ : state) {
        const Pair& p = pairs[k++ % pairs.size()];
        benchmark::DoNotOptimize(vh::emd(p.a, p.b));
    }
    state.SetLabel(vh::emd_detailed(pairs[0].a, pairs[0].b).method);
    report(state);
}

void BM_FastPartial(benchmark::State& state) {
    const auto pairs = make_pairs(static_cast<int>(state.range(0)), 1.3, 16, 2);
    std::size_t k = 0;
    for (auto _ : state) {
        const Pair& p = pairs[k++ % pairs.size()];
        benchmark::DoNotOptimize(vh::emd(p.a, p.b));
    }
    state.SetLabel(vh::emd_detailed(pairs[0].a, pairs[0].b).method);
    report(state);
}

// The same with 2^18 bins of distinct inputs in rotation (at least 16 pairs): BM_FastPartial cycles through 16 pairs
// only, few enough for the branch predictor to learn the partial path's data-dependent branches at <= 1024 bins.
void BM_FastPartialManyInputs(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    const auto pairs = make_pairs(n, 1.3, std::max(16, (1 << 18) / n), 2);
    std::size_t k = 0;
    for (auto _ : state) {
        const Pair& p = pairs[k++ % pairs.size()];
        benchmark::DoNotOptimize(vh::emd(p.a, p.b));
    }
    report(state);
}

void simplex_bench(benchmark::State& state, vh::EmdInit init, double ratio) {
    const auto pairs = make_pairs(static_cast<int>(state.range(0)), ratio, 8, 3);
    vh::DistanceOptions o;
    o.solver = vh::EmdSolver::Simplex;
    o.init = init;
    std::size_t k = 0;
    double pivots = 0, degenerate = 0;
    for (auto _ : state) {
        const Pair& p = pairs[k++ % pairs.size()];
        const vh::EmdResult r = vh::emd_detailed(p.a, p.b, o);
        pivots += static_cast<double>(r.stats.pivots);
        degenerate += static_cast<double>(r.stats.degenerate_pivots);
        benchmark::DoNotOptimize(r.distance);
    }
    state.counters["pivots"] = pivots / static_cast<double>(state.iterations());
    state.counters["degenerate"] = degenerate / static_cast<double>(state.iterations());
    report(state);
}

void BM_SimplexNorthWestPartial(benchmark::State& s) { simplex_bench(s, vh::EmdInit::NorthWest, 1.3); }
void BM_SimplexVogelPartial(benchmark::State& s) { simplex_bench(s, vh::EmdInit::Vogel, 1.3); }
void BM_SimplexNorthWestEqual(benchmark::State& s) { simplex_bench(s, vh::EmdInit::NorthWest, 1.0); }
void BM_SimplexVogelEqual(benchmark::State& s) { simplex_bench(s, vh::EmdInit::Vogel, 1.0); }

BENCHMARK(BM_FastEqualMass)->Arg(32)->Arg(256)->Arg(1024)->Arg(4096);
BENCHMARK(BM_FastPartial)->Arg(32)->Arg(256)->Arg(1024)->Arg(4096);
BENCHMARK(BM_FastPartialManyInputs)->Arg(32)->Arg(256)->Arg(1024)->Arg(4096);
BENCHMARK(BM_SimplexNorthWestPartial)->Arg(32)->Arg(256)->Arg(1024)->Arg(4096)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimplexVogelPartial)->Arg(32)->Arg(256)->Arg(1024)->Arg(4096)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimplexNorthWestEqual)->Arg(32)->Arg(256)->Arg(1024)->Arg(4096)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimplexVogelEqual)->Arg(32)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);

#ifdef VISHIST_HAVE_OPENCV
// Signature rows (weight, bin) of the non-zero bins.
cv::Mat signature(const std::vector<double>& h) {
    int rows = 0;
    for (double x : h) rows += x > 0 ? 1 : 0;
    cv::Mat m(rows, 2, CV_32F);
    int r = 0;
    for (std::size_t i = 0; i < h.size(); ++i)
        if (h[i] > 0) {
            m.at<float>(r, 0) = static_cast<float>(h[i]);
            m.at<float>(r, 1) = static_cast<float>(i);
            ++r;
        }
    return m;
}

// Both solvers on the same histograms in the same run: time ratio cv::EMD / ours and the largest |difference|.
// cv::EMD divides the optimal cost by the larger total, docs/semantics.md by the flow (the smaller total): the difference
// is taken after converting cv's value to our normalisation (times max total / min total).
void versus_opencv(benchmark::State& state, vh::EmdSolver solver, double ratio) {
    const auto pairs = make_pairs(static_cast<int>(state.range(0)), ratio, 4, 4);
    std::vector<std::pair<cv::Mat, cv::Mat>> sigs;
    std::vector<double> to_spec;
    for (const Pair& p : pairs) {
        sigs.emplace_back(signature(p.a), signature(p.b));
        double ta = 0, tb = 0;
        for (double x : p.a) ta += x;
        for (double x : p.b) tb += x;
        to_spec.push_back(std::max(ta, tb) / std::min(ta, tb));
    }
    vh::DistanceOptions o;
    o.solver = solver;
    double ours_s = 0, cv_s = 0, max_diff = 0;
    std::size_t k = 0;
    using clock = std::chrono::steady_clock;
    for (auto _ : state) {
        const std::size_t i = k++ % pairs.size();
        const auto t0 = clock::now();
        const double d = vh::emd(pairs[i].a, pairs[i].b, o);
        const auto t1 = clock::now();
        const float c = cv::EMD(sigs[i].first, sigs[i].second, cv::DIST_L1);
        const auto t2 = clock::now();
        ours_s += std::chrono::duration<double>(t1 - t0).count();
        cv_s += std::chrono::duration<double>(t2 - t1).count();
        max_diff = std::max(max_diff, std::abs(d - static_cast<double>(c) * to_spec[i]));
        benchmark::DoNotOptimize(d);
    }
    const double it = static_cast<double>(state.iterations());
    state.counters["ours_us"] = ours_s / it * 1e6;
    state.counters["cv_us"] = cv_s / it * 1e6;
    state.counters["cv_over_ours"] = cv_s / ours_s;
    state.counters["max_abs_diff"] = max_diff;
}

void BM_SimplexVsOpenCV(benchmark::State& s) { versus_opencv(s, vh::EmdSolver::Simplex, 1.3); }
void BM_SimplexVsOpenCVEqual(benchmark::State& s) { versus_opencv(s, vh::EmdSolver::Simplex, 1.0); }
void BM_FastVsOpenCV(benchmark::State& s) { versus_opencv(s, vh::EmdSolver::Auto, 1.3); }
BENCHMARK(BM_SimplexVsOpenCV)->Arg(32)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_SimplexVsOpenCVEqual)->Arg(32)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FastVsOpenCV)->Arg(32)->Arg(256)->Unit(benchmark::kMillisecond)->MinTime(1.0);
#endif

}  // namespace

BENCHMARK_MAIN();

// Tests of analysis/transport_simplex: the dense and line solvers against an independent brute force, and their flows.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "analysis/transport_simplex.hpp"

#include "analysis/transport_cases.hpp"

namespace vh {
namespace {

using namespace vh::test;

TEST(TransportSimplex, DenseMatchesBruteForceOnTinyRandomCases) {
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<int> size(1, 3), small(0, 3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 400; ++trial) {
        const int n = size(rng), m = size(rng);
        std::vector<double> a(n), b(m), c(n * m);
        const bool integral = trial % 2 == 0;  // integer masses and costs: many degenerate bases
        for (double& x : a) x = integral ? small(rng) : u(rng);
        for (double& x : b) x = integral ? small(rng) : u(rng);
        for (double& x : c) x = integral ? small(rng) : u(rng);
        for (EmdInit init : {EmdInit::NorthWest, EmdInit::Vogel}) {
            TransportOptions o;
            o.init = init;
            const double got = transport_simplex_dense(a, b, c, o).cost;
            const double want = brute_force_partial(a, b, c);
            ASSERT_NEAR(got, want, 1e-9 * (1 + want)) << "trial " << trial;
        }
    }
}

TEST(TransportSimplex, LineMatchesBruteForceOnTinyRandomCases) {
    std::mt19937_64 rng(2);
    for (int trial = 0; trial < 300; ++trial) {
        const int n = 1 + trial % 3;
        std::vector<double> a = random_hist(rng, n, 0.2), b = random_hist(rng, n, 0.2);
        if (trial % 3 == 0)
            for (double& x : a) x = std::round(x * 3);
        std::vector<double> xs(n), c(n * n);
        for (int i = 0; i < n; ++i) {
            xs[i] = i;
            for (int j = 0; j < n; ++j) c[i * n + j] = std::abs(i - j);
        }
        for (EmdInit init : {EmdInit::NorthWest, EmdInit::Vogel}) {
            TransportOptions o;
            o.init = init;
            const double got = transport_simplex_line(xs, a, xs, b, o).cost;
            const double want = brute_force_partial(a, b, c);
            ASSERT_NEAR(got, want, 1e-9 * (1 + want)) << "trial " << trial;
        }
    }
}

TEST(TransportSimplex, DenseAndLineAgreeOnMediumCases) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 60; ++trial) {
        const int n = 5 + trial % 20, m = 3 + trial % 17;
        std::vector<double> a = random_hist(rng, n), b = random_hist(rng, m);
        std::vector<double> xs(n), ys(m), c(n * m);
        for (int i = 0; i < n; ++i) xs[i] = 2 * i;
        for (int j = 0; j < m; ++j) ys[j] = 3 * j + 1;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < m; ++j) c[i * m + j] = std::abs(xs[i] - ys[j]);
        const double dense = transport_simplex_dense(a, b, c).cost;
        for (EmdInit init : {EmdInit::NorthWest, EmdInit::Vogel}) {
            TransportOptions o;
            o.init = init;
            EXPECT_NEAR(transport_simplex_line(xs, a, ys, b, o).cost, dense, 1e-9 * (1 + dense));
        }
    }
}

TEST(TransportSimplex, ReportsFlowsThatSatisfyTheConstraints) {
    std::mt19937_64 rng(4);
    std::vector<double> a = random_hist(rng, 40), b = random_hist(rng, 40);
    std::vector<double> xs(40);
    std::iota(xs.begin(), xs.end(), 0.0);
    TransportOptions o;
    o.want_flows = true;
    const TransportSolution s = transport_simplex_line(xs, a, xs, b, o);
    std::vector<double> out(40, 0.0), in(40, 0.0);
    double cost = 0.0, flow = 0.0;
    for (const TransportFlow& f : s.flows) {
        EXPECT_GT(f.amount, 0.0);
        out[f.from] += f.amount;
        in[f.to] += f.amount;
        cost += f.amount * std::abs(f.from - f.to);
        flow += f.amount;
    }
    for (int i = 0; i < 40; ++i) {
        EXPECT_LE(out[i], a[i] + 1e-12);
        EXPECT_LE(in[i], b[i] + 1e-12);
    }
    EXPECT_NEAR(flow, std::min(sum(a), sum(b)), 1e-12);
    EXPECT_NEAR(cost, s.cost, 1e-12);
}

}  // namespace
}  // namespace vh

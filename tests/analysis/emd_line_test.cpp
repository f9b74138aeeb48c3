// Tests of analysis/emd_line: the exact line fast paths (equal and partial mass) against closed forms and the simplex.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "analysis/emd_line.hpp"
#include "analysis/transport_simplex.hpp"

#include "analysis/transport_cases.hpp"

namespace vh {
namespace {

using namespace vh::test;

TEST(LineFastPath, EqualMassClosedForm) {
    const std::vector<double> a{1, 0, 0, 0}, b{0, 0, 0, 1};
    EXPECT_EQ(line_transport_cost_equal(a, b), 3.0);
    EXPECT_EQ(line_transport_cost_partial(a, b), 3.0);
}

// Adversarial shapes for the partial fast path: all mass in one bin, alternating zeros, one side much larger,
// equal masses except one bin, a heavy side then a light side (the slope trick's quadratic case: the work budget
// sends it to the potential greedy), integer masses. Each is checked against the simplex.
std::vector<std::pair<std::vector<double>, std::vector<double>>> adversarial_pairs(int n, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::pair<std::vector<double>, std::vector<double>>> out;
    auto add = [&](std::vector<double> a, std::vector<double> b) { out.emplace_back(std::move(a), std::move(b)); };
    std::vector<double> z(n, 0.0);
    {  // all of A in one bin, B spread (and the other way round), at both ends and in the middle
        for (int at : {0, n / 2, n - 1}) {
            std::vector<double> a = z, b = random_hist(rng, n, 0.3);
            a[at] = 0.5 * sum(b) + 0.1;
            add(a, b);
            a[at] = 3.0 * sum(b) + 0.1;
            add(a, b);
        }
    }
    {  // alternating zeros: A on even bins, B on odd bins, B slightly heavier / much heavier
        for (double ratio : {1.01, 1.5, 40.0}) {
            std::vector<double> a = z, b = z;
            for (int i = 0; i < n; ++i) (i % 2 == 0 ? a : b)[i] = 0.2 + u(rng);
            const double s = ratio * sum(a) / std::max(sum(b), 1e-300);
            for (double& x : b) x *= s;
            add(a, b);
        }
    }
    {  // one side much larger (x1e3, x1e5: the second goes to the potential greedy)
        for (double big : {1e3, 1e5}) {
            std::vector<double> a = random_hist(rng, n, 0.5), b = random_hist(rng, n, 0.5);
            for (double& x : b) x *= big;
            add(a, b);
        }
    }
    {  // equal masses except one bin
        std::vector<double> a = random_hist(rng, n, 0.2);
        std::vector<double> b = a;
        std::shuffle(b.begin(), b.end(), rng);
        const double ta = sum(a), tb = sum(b);
        for (double& x : b) x *= ta / std::max(tb, 1e-300);
        b[n / 3] += 0.25;
        add(a, b);
        b[n / 3] += 1e-9;
        add(b, a);
    }
    {  // all capacity on the left, all supply on the right (and mirrored): long monotone runs
        std::vector<double> a = z, b = z;
        for (int i = 0; i < n; ++i) (i < n / 2 ? b : a)[i] = (i < n / 2 ? 1.0 : 0.9);
        add(a, b);
        std::reverse(a.begin(), a.end());
        std::reverse(b.begin(), b.end());
        add(a, b);
    }
    {  // integer masses, many ties
        std::vector<double> a(n), b(n);
        for (int i = 0; i < n; ++i) {
            a[i] = std::floor(u(rng) * 3);
            b[i] = std::floor(u(rng) * 4);
        }
        add(a, b);
    }
    return out;
}

TEST(LineFastPath, AdversarialPartialCasesMatchSimplex) {
    std::mt19937_64 rng(21);
    int cases = 0;
    for (int n : {2, 3, 4, 5, 8, 13, 32, 64, 150}) {
        for (int rep = 0; rep < (n < 32 ? 10 : 2); ++rep) {
            for (const auto& [a, b] : adversarial_pairs(n, rng)) {
                if (sum(a) == 0 || sum(b) == 0) continue;
                const double simplex = emd(a, b, with_solver(EmdSolver::Simplex));
                const EmdResult fast = emd_detailed(a, b, with_solver(EmdSolver::Fast));
                ASSERT_NEAR(fast.distance, simplex, 1e-9 * std::max(1.0, simplex)) << "n=" << n << " case " << cases;
                ASSERT_NEAR(emd(b, a, with_solver(EmdSolver::Fast)), simplex, 1e-9 * std::max(1.0, simplex));
                ++cases;
            }
        }
    }
    EXPECT_GT(cases, 500);
}

TEST(LineFastPath, SlopeTrickMatchesPotentialGreedy) {
    // The dispatcher (slope trick when the totals differ by <= 1024x and the work budget holds) against the dual
    // potential greedy alone, on random and adversarial histograms up to 4096 bins.
    std::mt19937_64 rng(22);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto check = [](const std::vector<double>& a, const std::vector<double>& b, const char* what) {
        const double P = sum(a), Q = sum(b);
        if (P == 0 || Q == 0) return;
        const double fast = line_transport_cost_partial(a, b, P, Q);
        const double pot = line_transport_cost_partial_potential(a, b, P, Q);
        ASSERT_NEAR(fast, pot, 1e-10 * std::max(1.0, pot)) << what << " n=" << a.size();
        ASSERT_GE(fast, 0.0);
    };
    for (int trial = 0; trial < 3000; ++trial) {
        const int n = 1 + static_cast<int>(u(rng) * (trial < 2500 ? 64 : 1024));
        std::vector<double> a = random_hist(rng, n, u(rng) * 0.9), b = random_hist(rng, n, u(rng) * 0.9);
        if (trial % 4 == 0)
            for (double& x : b) x = std::round(x * 3);
        const double ratio = trial % 7 == 0 ? 1.0 : 1.0 + u(rng);
        for (double& x : b) x *= ratio * sum(a) / std::max(sum(b), 1e-300);
        check(a, b, "random");
    }
    for (int n : {256, 1024, 4096})
        for (const auto& [a, b] : adversarial_pairs(n, rng)) {
            check(a, b, "adversarial");
            check(b, a, "adversarial swapped");
        }
}

TEST(LineFastPath, QuadraticCaseStaysFast) {
    // Capacity on the left half, supply on the right: the sorted array would need ~n^2/4 shifts; the budget sends it
    // to the O(n log n) greedy. Closed form: bin h + i of the supply goes to bin h - 1 - i (distance 2i + 1); the
    // extra 0.5 of capacity at bin 0, the farthest, stays unused.
    const int n = 8192, h = n / 2;
    std::vector<double> a(n, 0.0), b(n, 0.0);
    for (int i = 0; i < h; ++i) b[i] = 1.0;
    for (int i = h; i < n; ++i) a[i] = 1.0;
    b[0] += 0.5;  // B heavier by 0.5 at its far end, so the matching above stays optimal
    double want = 0.0;
    for (int i = 0; i < h; ++i) want += 2.0 * i + 1.0;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_NEAR(line_transport_cost_partial(a, b), want, 1e-9 * want);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
}

}  // namespace
}  // namespace vh

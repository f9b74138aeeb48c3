// Tests of the histogram distances: simplex vs brute force, closed forms, fast paths, metric properties, edge cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "analysis/distance.hpp"
#include "analysis/emd_line.hpp"
#include "analysis/transport_simplex.hpp"
#include "core/error.hpp"

namespace vh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Brute force: the minimum over all vertices of the balanced transportation polytope (each a spanning tree of
// n+m-1 cells whose unique flow is >= 0). The dummy (zero cost) is added here, independently of the solver.
double brute_force_partial(std::vector<double> a, std::vector<double> b, std::vector<double> cost) {
    const int nr = static_cast<int>(a.size()), mr = static_cast<int>(b.size());
    const double sa = std::accumulate(a.begin(), a.end(), 0.0), sb = std::accumulate(b.begin(), b.end(), 0.0);
    int n = nr, m = mr;
    if (sa < sb) {
        a.push_back(sb - sa);
        ++n;
    } else if (sb < sa) {
        b.push_back(sa - sb);
        ++m;
    }
    auto c = [&](int i, int j) { return (i < nr && j < mr) ? cost[i * mr + j] : 0.0; };
    const int cells = n * m, need = n + m - 1;
    double best = kInf;
    std::vector<int> pick(need);
    std::function<void(int, int)> rec = [&](int start, int depth) {
        if (depth == need) {
            // Union-find: a spanning tree?
            std::vector<int> uf(n + m);
            std::iota(uf.begin(), uf.end(), 0);
            std::function<int(int)> find = [&](int x) { return uf[x] == x ? x : uf[x] = find(uf[x]); };
            for (int id : pick) {
                const int x = find(id / m), y = find(n + id % m);
                if (x == y) return;
                uf[x] = y;
            }
            // Peel leaves to get the unique flow.
            std::vector<double> rem(n + m);
            for (int i = 0; i < n; ++i) rem[i] = a[i];
            for (int j = 0; j < m; ++j) rem[n + j] = b[j];
            std::vector<char> used(need, 0);
            std::vector<double> f(need, 0.0);
            for (int round = 0; round < need; ++round) {
                std::vector<int> deg(n + m, 0);
                for (int k = 0; k < need; ++k)
                    if (!used[k]) {
                        ++deg[pick[k] / m];
                        ++deg[n + pick[k] % m];
                    }
                for (int k = 0; k < need; ++k) {
                    if (used[k]) continue;
                    const int x = pick[k] / m, y = n + pick[k] % m;
                    const int leaf = deg[x] == 1 ? x : (deg[y] == 1 ? y : -1);
                    if (leaf < 0) continue;
                    const int other = leaf == x ? y : x;
                    f[k] = rem[leaf];
                    rem[other] -= f[k];
                    rem[leaf] = 0;
                    used[k] = 1;
                    break;
                }
            }
            double total = 0.0;
            for (int k = 0; k < need; ++k) {
                if (f[k] < -1e-12) return;
                total += f[k] * c(pick[k] / m, pick[k] % m);
            }
            best = std::min(best, total);
            return;
        }
        for (int id = start; id <= cells - (need - depth); ++id) {
            pick[depth] = id;
            rec(id + 1, depth + 1);
        }
    };
    rec(0, 0);
    return best;
}

std::vector<double> random_hist(std::mt19937_64& rng, int n, double zero_share = 0.3, double scale = 1.0) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> h(n);
    for (double& x : h) x = u(rng) < zero_share ? 0.0 : u(rng) * scale;
    return h;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

DistanceOptions with_solver(EmdSolver s, EmdInit init = EmdInit::NorthWest) {
    DistanceOptions o;
    o.solver = s;
    o.init = init;
    return o;
}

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

TEST(Emd, SimplexMatchesClosedFormOnEqualMass) {
    std::mt19937_64 rng(5);
    for (int n : {2, 3, 5, 8, 17, 32, 64, 100, 256, 512}) {
        for (int trial = 0; trial < (n > 100 ? 4 : 20); ++trial) {
            std::vector<double> a = random_hist(rng, n), b = random_hist(rng, n);
            if (sum(a) == 0) a[0] = 1;
            if (sum(b) == 0) b[n - 1] = 1;
            // Equal mass exactly: scale b to a's total and put the rounding residue into one bin.
            const double ta = sum(a), tb = sum(b);
            for (double& x : b) x *= ta / tb;
            const std::vector<double> pa(a.begin(), a.end());
            double cp = 0, cq = 0, closed = 0;
            for (int i = 0; i < n; ++i) {
                cp += a[i];
                cq += b[i];
                closed += std::abs(cp - cq);
            }
            closed -= std::abs(cp - cq);
            closed /= ta;
            for (EmdInit init : {EmdInit::NorthWest, EmdInit::Vogel}) {
                const double got = emd(a, b, with_solver(EmdSolver::Simplex, init));
                ASSERT_NEAR(got, closed, 1e-9 * std::max(closed, 1e-3)) << "n=" << n << " trial " << trial;
            }
            EXPECT_NEAR(emd(a, b), closed, 1e-12 * std::max(1.0, closed));
        }
    }
}

TEST(Emd, PartialFastPathMatchesSimplex) {
    std::mt19937_64 rng(6);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int cases = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const int n = 1 + static_cast<int>(u(rng) * (trial < 3000 ? 12 : 200));
        const double zero_share = u(rng) * 0.9;
        std::vector<double> a = random_hist(rng, n, zero_share), b = random_hist(rng, n, zero_share);
        switch (trial % 5) {
            case 0:  // integer masses: degenerate
                for (double& x : a) x = std::round(x * 4);
                for (double& x : b) x = std::round(x * 4);
                break;
            case 1:  // tiny masses
                for (double& x : a) x *= 1e-30;
                break;
            case 2:  // very different totals
                for (double& x : b) x *= 1e3;
                break;
            default: break;
        }
        const double sa = sum(a), sb = sum(b);
        if (sa == 0 || sb == 0) continue;
        const EmdResult fast = emd_detailed(a, b, with_solver(EmdSolver::Fast));
        const double simplex = emd(a, b, with_solver(EmdSolver::Simplex));
        ASSERT_NEAR(fast.distance, simplex, 1e-9 * std::max(1.0, simplex))
            << "trial " << trial << " n=" << n << " method " << fast.method;
        ++cases;
    }
    EXPECT_GT(cases, 3000);
}

TEST(Emd, PartialFastPathMatchesVogelSimplexToo) {
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 2 + trial % 60;
        std::vector<double> a = random_hist(rng, n, 0.5), b = random_hist(rng, n, 0.5, 2.0);
        if (sum(a) == 0 || sum(b) == 0) continue;
        EXPECT_NEAR(emd(a, b, with_solver(EmdSolver::Fast)), emd(a, b, with_solver(EmdSolver::Simplex, EmdInit::Vogel)),
                    1e-9);
    }
}

TEST(Emd, MetricPropertiesOnEqualMass) {
    std::mt19937_64 rng(8);
    for (int trial = 0; trial < 300; ++trial) {
        const int n = 2 + trial % 50;
        auto make = [&] {
            std::vector<double> h = random_hist(rng, n, 0.3);
            h[trial % n] += 0.5;
            const double t = sum(h);
            for (double& x : h) x /= t;
            return h;
        };
        const std::vector<double> a = make(), b = make(), c = make();
        for (EmdSolver s : {EmdSolver::Auto, EmdSolver::Simplex}) {
            const DistanceOptions o = with_solver(s);
            const double ab = emd(a, b, o), ba = emd(b, a, o), bc = emd(b, c, o), ac = emd(a, c, o);
            EXPECT_NEAR(ab, ba, 1e-12);
            EXPECT_NEAR(emd(a, a, o), 0.0, 1e-15);
            EXPECT_LE(ac, ab + bc + 1e-12);
            EXPECT_GE(ab, 0.0);
        }
    }
}

TEST(Emd, SymmetricOnUnequalMass) {
    std::mt19937_64 rng(9);
    for (int trial = 0; trial < 200; ++trial) {
        const int n = 1 + trial % 40;
        std::vector<double> a = random_hist(rng, n, 0.4), b = random_hist(rng, n, 0.4, 3.0);
        if (sum(a) == 0 || sum(b) == 0) continue;
        EXPECT_NEAR(emd(a, b), emd(b, a), 1e-12);
        EXPECT_NEAR(emd(a, b, with_solver(EmdSolver::Simplex)), emd(b, a, with_solver(EmdSolver::Simplex)), 1e-9);
    }
}

TEST(Emd, EmptyHistograms) {
    const std::vector<double> z(8, 0.0), h{0, 1, 0, 0, 0, 0, 2, 0};
    for (EmdSolver s : {EmdSolver::Auto, EmdSolver::Simplex, EmdSolver::Fast}) {
        EXPECT_EQ(emd(z, z, with_solver(s)), 0.0);
        EXPECT_EQ(emd(z, h, with_solver(s)), kInf);
        EXPECT_EQ(emd(h, z, with_solver(s)), kInf);
    }
    const std::vector<double> none;
    EXPECT_EQ(emd(none, none), 0.0);
    EXPECT_EQ(emd_detailed(z, h).method, "empty");
}

TEST(Emd, SingleBinAndZeroBins) {
    const std::vector<double> a{3.0}, b{0.5};
    for (EmdSolver s : {EmdSolver::Auto, EmdSolver::Simplex, EmdSolver::Fast}) EXPECT_EQ(emd(a, b, with_solver(s)), 0.0);
    std::vector<double> p(1000, 0.0), q(1000, 0.0);
    p[10] = 1.0;
    q[990] = 2.0;
    for (EmdSolver s : {EmdSolver::Auto, EmdSolver::Simplex, EmdSolver::Fast})
        EXPECT_NEAR(emd(p, q, with_solver(s)), 980.0, 1e-9);
}

TEST(Emd, KnownPartialMatching) {
    // The lighter histogram goes to the nearest capacity: 1 unit at bin 2 into {bin 0: 5, bin 3: 0.5}.
    const std::vector<double> a{0, 0, 1, 0}, b{5, 0, 0, 0.5};
    // 0.5 travels 1 bin to bin 3, 0.5 travels 2 bins to bin 0: (0.5 + 1) / 1.
    for (EmdSolver s : {EmdSolver::Auto, EmdSolver::Simplex, EmdSolver::Fast})
        EXPECT_NEAR(emd(a, b, with_solver(s)), 1.5, 1e-12);
}

TEST(Emd, ScaleInvarianceFrom1e30To1e6) {
    std::mt19937_64 rng(10);
    for (int trial = 0; trial < 50; ++trial) {
        const int n = 2 + trial * 5;
        std::vector<double> a = random_hist(rng, n), b = random_hist(rng, n, 0.3, 1.7);
        if (sum(a) == 0 || sum(b) == 0) continue;
        const double ref = emd(a, b);
        for (double s : {1e-30, 1e-300, 1e6, 1e300}) {
            std::vector<double> as = a, bs = b;
            for (double& x : as) x *= s;
            for (double& x : bs) x *= s;
            EXPECT_NEAR(emd(as, bs), ref, 1e-9 * std::max(1.0, ref)) << s;
            EXPECT_NEAR(emd(as, bs, with_solver(EmdSolver::Simplex)), ref, 1e-9 * std::max(1.0, ref)) << s;
        }
    }
}

TEST(Emd, MixedScalesTinyIntoHuge) {
    // A nearly empty histogram (1e-30) against a huge one (1e6): the tiny mass still finds its nearest capacity.
    std::vector<double> a(64, 0.0), b(64, 0.0);
    a[3] = 1e-30;
    a[40] = 3e-30;
    b[0] = 1e6;
    b[45] = 2e6;
    b[63] = 1e6;
    const double want = (1e-30 * 3 + 3e-30 * 5) / 4e-30;
    for (EmdSolver s : {EmdSolver::Auto, EmdSolver::Simplex, EmdSolver::Fast}) {
        EXPECT_NEAR(emd(a, b, with_solver(s)), want, 1e-9 * want);
        EXPECT_NEAR(emd(b, a, with_solver(s)), want, 1e-9 * want);
    }
    // Tiny bins next to a huge one in the same histogram, against a tiny histogram.
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<double> p = random_hist(rng, 30, 0.5, 1e-30), q = random_hist(rng, 30, 0.5, 1e6);
        if (sum(p) == 0 || sum(q) == 0) continue;
        const double fast = emd(p, q, with_solver(EmdSolver::Fast));
        const double simplex = emd(p, q, with_solver(EmdSolver::Simplex));
        EXPECT_NEAR(fast, simplex, 1e-9 * std::max(1.0, simplex)) << trial;
    }
}

TEST(Emd, Works4096Bins) {
    std::mt19937_64 rng(12);
    std::vector<double> a = random_hist(rng, 4096, 0.5), b = random_hist(rng, 4096, 0.5, 1.3);
    const double fast = emd(a, b);
    const EmdResult simplex = emd_detailed(a, b, with_solver(EmdSolver::Simplex));
    EXPECT_NEAR(simplex.distance, fast, 1e-9 * std::max(1.0, fast));
    EXPECT_GT(simplex.stats.pivots, 0);
}

TEST(Emd, RejectsNanNegativeAndInfinity) {
    const std::vector<double> ok{1, 2, 3, 4};
    std::vector<double> bad{1, 2, 3, std::nan("")};
    try {
        emd(bad, ok);
        FAIL();
    } catch (const UsageError& e) {
        EXPECT_STREQ(e.what(), "histogram A has a NaN in bin 3");
    }
    bad = {1, -2, 3, 4};
    try {
        distance(ok, bad, {});
        FAIL();
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("histogram B has a negative value (-2) in bin 1"), std::string::npos);
    }
    bad = {1, kInf, 3, 4};
    EXPECT_THROW(emd(ok, bad), UsageError);
    const std::vector<double> shorter{1, 2};
    EXPECT_THROW(emd(ok, shorter), UsageError);
    DistanceOptions l1;
    l1.metric = Metric::L1;
    EXPECT_THROW(distance(ok, shorter, l1), UsageError);
}

TEST(Emd, HugeFiniteValuesWhoseTotalsOverflowAreAccepted) {
    // The input scan flags non-finite totals; finite values near the top of the range must still be accepted.
    const double big = std::numeric_limits<double>::max() / 2;
    const std::vector<double> a{big, big, 0, 0}, b{0, 0, big, big};
    EXPECT_NEAR(emd(a, b), 2.0, 1e-12);
    EXPECT_NEAR(emd(a, b, with_solver(EmdSolver::Simplex)), 2.0, 1e-12);
    const std::vector<double> c{big, big, 0, big};
    EXPECT_NEAR(emd(a, c), 0.0, 1e-12);
    EXPECT_THROW(emd(a, std::vector<double>{0, -0.0, -1e-300, 1}), UsageError);
}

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

TEST(Distance, OtherMetricsByDefinition) {
    const std::vector<double> h{1, 0, 2, 1}, k{0, 1, 1, 2};
    DistanceOptions o;
    o.metric = Metric::L1;
    EXPECT_DOUBLE_EQ(distance(h, k, o), 4.0);
    o.metric = Metric::L2;
    EXPECT_DOUBLE_EQ(distance(h, k, o), 2.0);
    parse_metric("lp:3", o);
    EXPECT_EQ(o.metric, Metric::Lp);
    EXPECT_DOUBLE_EQ(distance(h, k, o), std::cbrt(4.0));
    o.metric = Metric::Intersection;  // 1 - (0+0+1+1)/4
    EXPECT_DOUBLE_EQ(distance(h, k, o), 0.5);
    o.metric = Metric::Match;  // cumulative 1,1,3,4 vs 0,1,2,4
    EXPECT_DOUBLE_EQ(distance(h, k, o), 2.0);
    o.metric = Metric::Quadratic;
    std::vector<double> z(4);
    double q = 0;
    for (int i = 0; i < 4; ++i) z[i] = h[i] - k[i];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) q += z[i] * z[j] * (1.0 - std::abs(i - j) / 3.0);
    EXPECT_NEAR(distance(h, k, o), std::sqrt(q), 1e-12);
}

TEST(Distance, QuadraticFormMatchesDirectSum) {
    std::mt19937_64 rng(13);
    DistanceOptions o;
    o.metric = Metric::Quadratic;
    for (int n : {1, 2, 3, 7, 32, 100}) {
        std::vector<double> h = random_hist(rng, n), k = random_hist(rng, n);
        double q = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                q += (h[i] - k[i]) * (h[j] - k[j]) * (n == 1 ? 1.0 : 1.0 - std::abs(i - j) / double(n - 1));
        EXPECT_NEAR(distance(h, k, o), std::sqrt(std::max(0.0, q)), 1e-9) << n;
    }
}

TEST(Distance, EmptyAndScaledInputsForOtherMetrics) {
    const std::vector<double> z(5, 0.0), h{0, 1, 0, 2, 0};
    DistanceOptions o;
    for (const char* m : {"l1", "l2", "lp:1.5", "intersection", "quadratic", "match"}) {
        parse_metric(m, o);
        EXPECT_EQ(distance(z, z, o), 0.0) << m;
        EXPECT_EQ(distance(h, h, o), 0.0) << m;
        std::vector<double> hs = h, zs = z;
        for (double& x : hs) x *= 1e300;
        const double big = distance(hs, z, o), ref = distance(h, z, o);
        if (std::string(m) == "intersection")
            EXPECT_EQ(big, ref);
        else
            EXPECT_NEAR(big / 1e300, ref, 1e-12 * ref) << m;
    }
    o.metric = Metric::Intersection;
    EXPECT_EQ(distance(h, z, o), 1.0);  // b empty, a not
    EXPECT_EQ(distance(z, h, o), 1.0);
}

TEST(Distance, ParseMetricAndSolver) {
    DistanceOptions o;
    parse_metric("lp:2.5", o);
    EXPECT_EQ(metric_name(o), "lp:2.5");
    EXPECT_THROW(parse_metric("lp:", o), UsageError);
    EXPECT_THROW(parse_metric("lp:0.5", o), UsageError);
    EXPECT_THROW(parse_metric("lp:2x", o), UsageError);
    EXPECT_THROW(parse_metric("cosine", o), UsageError);
    parse_metric("emd", o);
    EXPECT_EQ(o.metric, Metric::Emd);
    EXPECT_EQ(parse_emd_solver("simplex"), EmdSolver::Simplex);
    EXPECT_THROW(parse_emd_solver("x"), UsageError);
    EXPECT_EQ(parse_emd_init("vogel"), EmdInit::Vogel);
    EXPECT_EQ(parse_emd_init("nw"), EmdInit::NorthWest);
    EXPECT_THROW(parse_emd_init("russell"), UsageError);
}

}  // namespace
}  // namespace vh

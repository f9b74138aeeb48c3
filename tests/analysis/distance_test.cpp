// Tests of analysis/distance: EMD through every solver against closed forms, metric properties, edge cases and the other metrics.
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

#include "analysis/transport_cases.hpp"

namespace vh {
namespace {

using namespace vh::test;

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

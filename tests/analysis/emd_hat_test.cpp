// Tests of EMD-hat: closed forms, an exact LP (GLPK, rational arithmetic) on random inputs, metric axioms, its
// gradient as a dual certificate and against finite differences, scaling and bad input.
#include <gtest/gtest.h>
#include <glpk.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "analysis/distance.hpp"
#include "analysis/emd_hat.hpp"
#include "common/error.hpp"

namespace vh {
namespace {

using Hist = std::vector<double>;

double total(const Hist& h) { return std::accumulate(h.begin(), h.end(), 0.0); }

struct GlpDeleter {
    void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

// EMD-hat by its literal definition, solved by GLPK: min sum f_ij |i-j| under sum_j f_ij <= a_i,
// sum_i f_ij <= b_j, sum f = min(sum a, sum b), then + alpha (B-1) |sum a - sum b|. The total-flow row is written
// as "the lighter side fully matched" (its rows equalities): the same set, and exact in rational arithmetic, where
// a rounded double total could exceed the exact sum of the capacities. glp_exact finishes in rational
// arithmetic; it converts the input doubles to rationals with a finite precision (seen: 1.6365752932329012 read
// as 1.6365752931067934), so the inputs of the LP tests are multiples of 1/256, which it reads exactly.
double glpk_emd_hat(const Hist& a, const Hist& b, double alpha) {
    const int n = static_cast<int>(a.size());
    if (n == 0) return 0.0;
    glp_term_out(GLP_OFF);
    std::unique_ptr<glp_prob, GlpDeleter> lp(glp_create_prob());
    glp_set_obj_dir(lp.get(), GLP_MIN);
    glp_add_rows(lp.get(), 2 * n);
    const bool a_lighter = total(a) <= total(b);
    for (int i = 0; i < n; ++i) {
        glp_set_row_bnds(lp.get(), 1 + i, a_lighter ? GLP_FX : GLP_UP, a_lighter ? a[i] : 0.0, a[i]);
        glp_set_row_bnds(lp.get(), 1 + n + i, a_lighter ? GLP_UP : GLP_FX, a_lighter ? 0.0 : b[i], b[i]);
    }
    glp_add_cols(lp.get(), n * n);
    std::vector<int> ia{0}, ja{0};
    std::vector<double> ar{0.0};
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const int col = 1 + i * n + j;
            glp_set_col_bnds(lp.get(), col, GLP_LO, 0.0, 0.0);
            glp_set_obj_coef(lp.get(), col, std::abs(i - j));
            for (int row : {1 + i, 1 + n + j}) {
                ia.push_back(row);
                ja.push_back(col);
                ar.push_back(1.0);
            }
        }
    glp_load_matrix(lp.get(), static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
    glp_smcp parm;
    glp_init_smcp(&parm);
    EXPECT_EQ(glp_simplex(lp.get(), &parm), 0);
    EXPECT_EQ(glp_exact(lp.get(), &parm), 0);
    EXPECT_EQ(glp_get_status(lp.get()), GLP_OPT);
    return glp_get_obj_val(lp.get()) + alpha * (n - 1) * std::abs(total(a) - total(b));
}

Hist random_hist(std::mt19937_64& rng, int n, double zero_share, bool integer, double scale) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Hist h(n);
    for (double& x : h) {
        if (u(rng) < zero_share) x = 0.0;
        else x = integer ? std::floor(1.0 + 5.0 * u(rng)) : u(rng);
        x *= scale;
    }
    return h;
}

// The same rounded to multiples of 1/256 (exact for GLPK, see glpk_emd_hat).
Hist dyadic_hist(std::mt19937_64& rng, int n, double zero_share, bool integer, double scale) {
    Hist h = random_hist(rng, n, zero_share, integer, scale);
    for (double& x : h) x = std::round(x * 256.0) / 256.0;
    return h;
}

DistanceOptions with_alpha(double alpha, EmdSolver solver = EmdSolver::Auto) {
    DistanceOptions o;
    o.metric = Metric::EmdHat;
    o.alpha = alpha;
    o.solver = solver;
    return o;
}

TEST(EmdHat, ClosedForms) {
    const DistanceOptions o = with_alpha(1.0);
    // Equal unit masses in bins 1 and 6 of 8: plain transport, 3 x 5.
    Hist a(8, 0.0), b(8, 0.0);
    a[1] = 3.0;
    b[6] = 3.0;
    EXPECT_DOUBLE_EQ(emd_hat(a, b, o), 15.0);
    // Unequal: 2 units move 5 bins, 1 unit unmatched at alpha (B-1) = 7.
    a[1] = 2.0;
    EXPECT_DOUBLE_EQ(emd_hat(a, b, o), 2.0 * 5.0 + 7.0);
    EXPECT_DOUBLE_EQ(emd_hat(a, b, with_alpha(0.5)), 2.0 * 5.0 + 3.5);
    // One side empty: all the mass pays the penalty.
    const Hist z(8, 0.0);
    EXPECT_DOUBLE_EQ(emd_hat(z, b, o), 3.0 * 7.0);
    EXPECT_DOUBLE_EQ(emd_hat(a, z, o), 2.0 * 7.0);
    EXPECT_DOUBLE_EQ(emd_hat(z, z, o), 0.0);
    // F * M against M (the `--scale F` goal): the seed's emd is 0, EMD-hat is (F-1) |M| (B-1) alpha.
    Hist m{0.1, 0.4, 0.2, 0.0, 0.3};
    Hist fm = m;
    for (double& x : fm) x *= 2.0;
    DistanceOptions seed;
    EXPECT_DOUBLE_EQ(emd(fm, m, seed), 0.0);
    EXPECT_NEAR(emd_hat(fm, m, o), 1.0 * 4.0, 1e-14);
    // Identity, single bin, zero bins.
    EXPECT_DOUBLE_EQ(emd_hat(m, m, o), 0.0);
    EXPECT_DOUBLE_EQ(emd_hat(Hist{2.0}, Hist{5.0}, o), 0.0);  // B - 1 = 0
    EXPECT_DOUBLE_EQ(emd_hat(Hist{}, Hist{}, o), 0.0);
}

TEST(EmdHat, EqualsSeedEmdTimesFlowPlusPenalty) {
    std::mt19937_64 rng(7);
    for (int t = 0; t < 500; ++t) {
        const int n = 1 + static_cast<int>(rng() % 300);
        const Hist a = random_hist(rng, n, 0.3, false, 1.0), b = random_hist(rng, n, 0.3, false, 1.3);
        if (total(a) == 0.0 || total(b) == 0.0) continue;
        const double expect = emd(a, b) * std::min(total(a), total(b)) + (n - 1) * std::abs(total(a) - total(b));
        EXPECT_NEAR(emd_hat(a, b, with_alpha(1.0)), expect, 1e-9 * (1.0 + expect)) << "n=" << n;
    }
}

TEST(EmdHat, MatchesExactLpOnRandomInputs) {
    std::mt19937_64 rng(2026);
    int cases = 0;
    for (int t = 0; t < 240; ++t) {
        const int n = 1 + static_cast<int>(rng() % 18);
        const bool integer = t % 3 == 0;  // degenerate LPs (ties everywhere)
        const double zero_share = (t % 4) * 0.25;
        const double scale_b = t % 5 == 0 ? 1.0 : 0.3 + 2.0 * std::uniform_real_distribution<double>(0, 1)(rng);
        const Hist a = dyadic_hist(rng, n, zero_share, integer, 1.0);
        const Hist b = dyadic_hist(rng, n, zero_share, integer, scale_b);
        const double alpha = (t % 2 == 0) ? 1.0 : 0.5 + static_cast<double>(t % 7) * 0.25;
        const double lp = glpk_emd_hat(a, b, alpha);
        for (EmdSolver solver : {EmdSolver::Auto, EmdSolver::Simplex, EmdSolver::Fast}) {
            const DistanceOptions o = with_alpha(alpha, solver);
            EXPECT_NEAR(emd_hat(a, b, o), lp, 1e-12 * (1.0 + lp)) << "t=" << t << " n=" << n;
            const EmdHatResult r = emd_hat_detailed(a, b, o);
            EXPECT_EQ(r.value, emd_hat(a, b, o));
            EXPECT_NEAR(r.transport + r.mass_penalty, r.value, 1e-12 * (1.0 + lp));
        }
        ++cases;
    }
    EXPECT_EQ(cases, 240);
}

TEST(EmdHat, MetricAxioms) {
    std::mt19937_64 rng(11);
    for (double alpha : {0.5, 1.0, 3.0}) {
        const DistanceOptions o = with_alpha(alpha);
        for (int t = 0; t < 400; ++t) {
            const int n = 1 + static_cast<int>(rng() % 40);
            const double s1 = 0.5 + (rng() % 100) / 50.0, s2 = 0.5 + (rng() % 100) / 50.0;
            const Hist a = random_hist(rng, n, 0.4, t % 2 == 0, 1.0), b = random_hist(rng, n, 0.4, false, s1),
                       c = random_hist(rng, n, 0.4, false, s2);
            const double ab = emd_hat(a, b, o), ba = emd_hat(b, a, o), bc = emd_hat(b, c, o), ac = emd_hat(a, c, o);
            EXPECT_NEAR(ab, ba, 1e-10 * (1 + ab));
            EXPECT_GE(ab, 0.0);
            EXPECT_EQ(emd_hat(a, a, o), 0.0);
            EXPECT_LE(ac, ab + bc + 1e-10 * (1 + ac)) << "alpha=" << alpha << " t=" << t;
        }
    }
    // Why alpha >= 0.5: unit masses at the two ends against the empty histogram z give d(a,c) = B-1 and
    // d(a,z) + d(z,c) = 2 alpha (B-1), so the triangle inequality holds exactly down to alpha = 0.5 (tight there).
    Hist a{1.0, 0.0, 0.0}, z{0.0, 0.0, 0.0}, c{0.0, 0.0, 1.0};
    EXPECT_DOUBLE_EQ(emd_hat(a, c, with_alpha(0.5)), emd_hat(a, z, with_alpha(0.5)) + emd_hat(z, c, with_alpha(0.5)));
    EXPECT_THROW(emd_hat(a, c, with_alpha(0.4)), UsageError);
}

TEST(EmdHat, HomogeneousAcrossScales) {
    std::mt19937_64 rng(5);
    const DistanceOptions o = with_alpha(1.0);
    for (int t = 0; t < 50; ++t) {
        const int n = 2 + static_cast<int>(rng() % 100);
        const Hist a = random_hist(rng, n, 0.2, false, 1.0), b = random_hist(rng, n, 0.2, false, 1.7);
        const double v = emd_hat(a, b, o);
        for (double k : {0x1p-1000, 0x1p-300, 0x1p20, 0x1p900}) {
            Hist ka = a, kb = b;
            for (double& x : ka) x *= k;
            for (double& x : kb) x *= k;
            EXPECT_NEAR(emd_hat(ka, kb, o) / k, v, 1e-12 * (1 + v));
            const EmdHatResult r = emd_hat_detailed(ka, kb, o);
            const EmdHatResult r1 = emd_hat_detailed(a, b, o);
            EXPECT_EQ(r.grad_a, r1.grad_a);
            EXPECT_EQ(r.grad_b, r1.grad_b);
        }
    }
}

// The gradient is an optimal dual solution of the unbalanced LP: feasible (u_i + v_j <= |i-j|, u, v <= alpha
// (B-1)) with dual objective sum a u + sum b v equal to the exact LP value. That certifies it as a subgradient.
TEST(EmdHatGradient, IsAnOptimalDualCertificate) {
    std::mt19937_64 rng(99);
    for (int t = 0; t < 300; ++t) {
        const int n = 1 + static_cast<int>(rng() % 16);
        const double alpha = t % 3 == 0 ? 0.5 : 1.0;
        const double zero_share = (t % 5) * 0.2;
        Hist a = dyadic_hist(rng, n, zero_share, t % 2 == 0, 1.0);
        Hist b = dyadic_hist(rng, n, zero_share, false, t % 4 == 0 ? 1.0 : 1.6);
        if (t % 7 == 0) b = a;  // equal masses
        if (t % 11 == 0) std::swap(a, b);
        const EmdHatResult r = emd_hat_detailed(a, b, with_alpha(alpha));
        const double pen = alpha * (n - 1);
        ASSERT_EQ(r.grad_a.size(), static_cast<std::size_t>(n));
        double dual = 0.0;
        for (int i = 0; i < n; ++i) {
            EXPECT_LE(r.grad_a[i], pen + 1e-12);
            EXPECT_LE(r.grad_b[i], pen + 1e-12);
            for (int j = 0; j < n; ++j)
                EXPECT_LE(r.grad_a[i] + r.grad_b[j], std::abs(i - j) + 1e-12) << "t=" << t << " i=" << i << " j=" << j;
            dual += a[i] * r.grad_a[i] + b[i] * r.grad_b[i];
        }
        const double lp = glpk_emd_hat(a, b, alpha);
        EXPECT_NEAR(dual, lp, 1e-12 * (1 + lp)) << "t=" << t;
    }
}

// Central differences, where the one-sided differences agree (EMD-hat is piecewise linear, so away from a kink
// the difference quotient equals the derivative up to rounding).
TEST(EmdHatGradient, MatchesFiniteDifferences) {
    std::mt19937_64 rng(3);
    int checked = 0, coords = 0;
    for (int t = 0; t < 60; ++t) {
        const int n = 4 + static_cast<int>(rng() % 60);
        const double alpha = t % 2 == 0 ? 1.0 : 0.75;
        const DistanceOptions o = with_alpha(alpha);
        Hist a = random_hist(rng, n, 0.0, false, 1.0), b = random_hist(rng, n, 0.0, false, 1.0);
        for (double& x : b) x *= (t % 3 == 0 ? 0.6 : 1.4);
        const EmdHatResult r = emd_hat_detailed(a, b, o);
        const double h = 1e-7;
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i < n; ++i) {
                Hist& x = side == 0 ? a : b;
                const double x0 = x[i];
                x[i] = x0 + h;
                const double up = emd_hat(a, b, o);
                x[i] = x0 - h;
                const double down = emd_hat(a, b, o);
                x[i] = x0;
                const double fwd = (up - r.value) / h, bwd = (r.value - down) / h;
                ++coords;
                if (std::abs(fwd - bwd) > 1e-4) continue;  // a kink
                ++checked;
                const double g = side == 0 ? r.grad_a[i] : r.grad_b[i];
                EXPECT_NEAR((up - down) / (2 * h), g, 1e-5 * (1 + std::abs(g))) << "t=" << t << " i=" << i;
            }
    }
    // Random continuous masses are almost never at a kink.
    EXPECT_GT(checked, coords * 9 / 10);
}

TEST(EmdHatGradient, ClosedFormsAtTheEdges) {
    const DistanceOptions o = with_alpha(1.0);
    const Hist z(5, 0.0);
    Hist b(5, 0.0);
    b[3] = 2.0;
    // a empty: adding mass at i costs its distance to bin 3 and saves the penalty 4.
    EmdHatResult r = emd_hat_detailed(z, b, o);
    EXPECT_EQ(r.grad_a, (Hist{3 - 4.0, 2 - 4.0, 1 - 4.0, 0 - 4.0, 1 - 4.0}));
    EXPECT_EQ(r.grad_b, (Hist{1.0, 2.0, 3.0, 4.0, 3.0}));  // 4 on b's support (each unit there is unmatched)
    r = emd_hat_detailed(b, z, o);
    EXPECT_EQ(r.grad_b, (Hist{-1.0, -2.0, -3.0, -4.0, -3.0}));
    r = emd_hat_detailed(z, z, o);
    EXPECT_EQ(r.grad_a, Hist(5, 0.0));
    // Lighter a at bin 0 against b at bin 3: moving a's unit right lowers the cost by 1 per bin.
    Hist a(5, 0.0);
    a[0] = 1.0;
    r = emd_hat_detailed(a, b, o);
    EXPECT_DOUBLE_EQ(r.value, 3.0 + 4.0);
    EXPECT_DOUBLE_EQ(r.grad_a[0] - r.grad_a[1], 1.0);
    EXPECT_DOUBLE_EQ(r.grad_a[0], 3.0 - 4.0);  // one more unit at 0 travels 3 and saves 4
    // Equal masses: the subgradient in the total-mass direction is the middle of its range.
    Hist c(5, 0.0);
    c[0] = 2.0;
    r = emd_hat_detailed(c, b, o);
    EXPECT_DOUBLE_EQ(r.value, 6.0);
    double dual = 0.0;
    for (int i = 0; i < 5; ++i) dual += c[i] * r.grad_a[i] + b[i] * r.grad_b[i];
    EXPECT_DOUBLE_EQ(dual, 6.0);
}

TEST(EmdHat, RejectsBadInput) {
    const DistanceOptions o = with_alpha(1.0);
    EXPECT_THROW(emd_hat(Hist{1.0, NAN}, Hist{1.0, 1.0}, o), UsageError);
    EXPECT_THROW(emd_hat(Hist{1.0, -1.0}, Hist{1.0, 1.0}, o), UsageError);
    EXPECT_THROW(emd_hat(Hist{1.0}, Hist{1.0, 1.0}, o), UsageError);
    EXPECT_THROW(emd_hat_detailed(Hist{1.0, INFINITY}, Hist{1.0, 1.0}, o), UsageError);
    DistanceOptions p;
    parse_metric("emd-hat", p);
    EXPECT_EQ(p.metric, Metric::EmdHat);
    EXPECT_EQ(p.alpha, 1.0);
    EXPECT_EQ(metric_name(p), "emd-hat");
    parse_metric("emd-hat:0.75", p);
    EXPECT_EQ(p.alpha, 0.75);
    EXPECT_EQ(metric_name(p), "emd-hat:0.75");
    EXPECT_THROW(parse_metric("emd-hat:0.4", p), UsageError);
    EXPECT_THROW(parse_metric("emd-hat:", p), UsageError);
    EXPECT_THROW(parse_metric("emd-hat:x", p), UsageError);
    // distance() dispatches to it.
    EXPECT_EQ(distance(Hist{1.0, 0.0}, Hist{0.0, 3.0}, p), emd_hat(Hist{1.0, 0.0}, Hist{0.0, 3.0}, p));
}

TEST(EmdHat, Works4096Bins) {
    std::mt19937_64 rng(1);
    const Hist a = random_hist(rng, 4096, 0.3, false, 1.0), b = random_hist(rng, 4096, 0.3, false, 1.3);
    const double fast = emd_hat(a, b, with_alpha(1.0));
    const double simplex = emd_hat(a, b, with_alpha(1.0, EmdSolver::Simplex));
    EXPECT_NEAR(fast, simplex, 1e-9 * fast);
    const EmdHatResult r = emd_hat_detailed(a, b, with_alpha(1.0));
    double dual = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) dual += a[i] * r.grad_a[i] + b[i] * r.grad_b[i];
    EXPECT_NEAR(dual, fast, 1e-9 * fast);
}

}  // namespace
}  // namespace vh

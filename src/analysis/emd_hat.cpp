// EMD-hat (Pele & Werman): the partial-matching transport cost of `emd` plus alpha (B-1) per unit of mass difference,
// by the exact line paths or the simplex, and its gradient from the exact 1D dual potential.
#include "analysis/emd_hat.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/emd_line.hpp"
#include "common/error.hpp"

namespace vh {
namespace {

void check_inputs(std::span<const double> a, std::span<const double> b, const DistanceOptions& options) {
    validate_histogram(a, "A");
    validate_histogram(b, "B");
    if (a.size() != b.size())
        throw UsageError("histograms A and B have different bin counts (" + std::to_string(a.size()) + " and " +
                         std::to_string(b.size()) + ")");
    if (!(options.alpha >= 0.5) || !std::isfinite(options.alpha))
        throw UsageError("emd-hat needs alpha >= 0.5 (got " + std::to_string(options.alpha) + ")");
}

// The inputs, multiplied by a power of two when their largest value is far from 1 (exact: no rounding), so that
// nothing over- or underflows; EMD-hat is homogeneous of degree 1, its gradient of degree 0.
struct Scaled {
    std::span<const double> a, b;
    std::vector<double> sa, sb;
    double scale = 1.0;  // value(raw) = value(a, b) / scale
    double ta = 0.0, tb = 0.0;
};

void prepare(std::span<const double> a, std::span<const double> b, Scaled& s) {
    double mx = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) mx = std::max(mx, std::max(a[i], b[i]));
    s.a = a;
    s.b = b;
    if (mx > 0.0) {
        int e = 0;
        std::frexp(mx, &e);
        const double f = std::ldexp(1.0, -e);
        if (f > 0x1p200 || f < 0x1p-200) {
            s.scale = f;
            s.sa.resize(a.size());
            s.sb.resize(b.size());
            for (std::size_t i = 0; i < a.size(); ++i) {
                s.sa[i] = a[i] * f;
                s.sb[i] = b[i] * f;
            }
            s.a = s.sa;
            s.b = s.sb;
        }
    }
    for (std::size_t i = 0; i < s.a.size(); ++i) {
        s.ta += s.a[i];
        s.tb += s.b[i];
    }
}

// Equal masses up to the rounding of the two sums (the same test as `emd`).
bool equal_mass(const Scaled& s) {
    const double tol = 4.0 * std::numeric_limits<double>::epsilon() * static_cast<double>(s.a.size() + 1);
    return std::abs(s.ta - s.tb) <= tol * std::max(s.ta, s.tb);
}

// The transport part on the scaled inputs, and the method used.
double transport_cost(const Scaled& s, const DistanceOptions& options, std::string& method, TransportStats& stats) {
    if (s.ta == 0.0 || s.tb == 0.0) {
        method = "empty";
        return 0.0;
    }
    if (options.solver == EmdSolver::Simplex) {
        std::vector<double> xs, pa, ys, pb;
        for (std::size_t i = 0; i < s.a.size(); ++i) {
            if (s.a[i] > 0) {
                xs.push_back(static_cast<double>(i));
                pa.push_back(s.a[i]);
            }
            if (s.b[i] > 0) {
                ys.push_back(static_cast<double>(i));
                pb.push_back(s.b[i]);
            }
        }
        TransportOptions topt;
        topt.init = options.init;
        const TransportSolution sol = transport_simplex_line(xs, pa, ys, pb, topt);
        method = "simplex";
        stats = sol.stats;
        return sol.cost;
    }
    if (equal_mass(s)) {
        method = "cdf";
        return line_transport_cost_equal(s.a, s.b);
    }
    method = "line-partial";
    return line_transport_cost_partial(s.a, s.b, s.ta, s.tb);
}

// One side empty: phi_i = the distance from bin i to the nearest non-empty bin of `other` (1-Lipschitz, 0 on
// other's support), grad of the empty side = phi - pen (the one-sided derivative of adding mass there), grad of
// `other` = pen - phi: the same form as the unequal case, and dual feasible (u_i + v_j = phi_i - phi_j <= |i-j|).
void gradient_one_empty(std::span<const double> other, double pen, std::vector<double>& g_empty,
                        std::vector<double>& g_other) {
    const std::size_t n = other.size();
    constexpr double kFar = std::numeric_limits<double>::infinity();
    std::vector<double> dist(n, kFar);
    double last = -kFar;
    for (std::size_t i = 0; i < n; ++i) {
        if (other[i] > 0) last = static_cast<double>(i);
        dist[i] = static_cast<double>(i) - last;
    }
    last = kFar;
    for (std::size_t i = n; i-- > 0;) {
        if (other[i] > 0) last = static_cast<double>(i);
        dist[i] = std::min(dist[i], last - static_cast<double>(i));
    }
    g_empty.resize(n);
    g_other.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        g_empty[i] = dist[i] - pen;
        g_other[i] = pen - dist[i];
    }
}

void gradient(const Scaled& s, double pen, EmdHatResult& out) {
    const std::size_t n = s.a.size();
    // Both empty: 0 (EMD-hat >= 0 = the value, and (0, 0) is dual feasible).
    out.grad_a.assign(n, 0.0);
    out.grad_b.assign(n, 0.0);
    if (n == 0 || (s.ta == 0.0 && s.tb == 0.0)) return;
    if (s.ta == 0.0) return gradient_one_empty(s.b, pen, out.grad_a, out.grad_b);
    if (s.tb == 0.0) return gradient_one_empty(s.a, pen, out.grad_b, out.grad_a);
    if (equal_mass(s)) {
        // Balanced dual: u = psi + c, v = -psi - c with psi_i = sum_{k=i}^{B-2} sign(A^_k - B^_k). Feasible for the
        // bounds u, v <= pen for c in [-pen - min psi, pen - max psi]; the middle is taken (the kink of |sum a -
        // sum b|: the lighter-a and heavier-a limits are the two ends).
        std::vector<double> psi(n, 0.0);
        double run = 0.0;
        std::vector<double> sgn(n, 0.0);
        for (std::size_t k = 0; k + 1 < n; ++k) {
            run += s.a[k] - s.b[k];
            sgn[k] = run > 0 ? 1.0 : (run < 0 ? -1.0 : 0.0);
        }
        for (std::size_t i = n - 1; i-- > 0;) psi[i] = psi[i + 1] + sgn[i];
        const auto [lo, hi] = std::minmax_element(psi.begin(), psi.end());
        const double c = -(*lo + *hi) / 2.0;
        for (std::size_t i = 0; i < n; ++i) {
            out.grad_a[i] = psi[i] + c;
            out.grad_b[i] = -psi[i] - c;
        }
        return;
    }
    // Unequal: p the lighter side. The partial problem's dual potential phi (>= 0, 1-Lipschitz) prices a unit of
    // p at bin i by phi_i and a unit of capacity of q at bin j by -phi_j; the penalty pen (|sum q - sum p|) moves
    // by -1 / +1 per unit of p / q.
    const bool a_lighter = s.ta < s.tb;
    std::vector<double> phi(n, 0.0);
    if (a_lighter) line_transport_potential_partial(s.a, s.b, s.ta, s.tb, phi);
    else line_transport_potential_partial(s.b, s.a, s.tb, s.ta, phi);
    std::vector<double>& gp = a_lighter ? out.grad_a : out.grad_b;
    std::vector<double>& gq = a_lighter ? out.grad_b : out.grad_a;
    for (std::size_t i = 0; i < n; ++i) {
        gp[i] = phi[i] - pen;
        gq[i] = pen - phi[i];
    }
}

}  // namespace

double emd_hat(std::span<const double> a, std::span<const double> b, const DistanceOptions& options) {
    check_inputs(a, b, options);
    Scaled s;
    prepare(a, b, s);
    if (s.a.empty()) return 0.0;
    std::string method;
    TransportStats stats;
    const double cost = transport_cost(s, options, method, stats);
    const double pen = options.alpha * static_cast<double>(s.a.size() - 1);
    return (cost + pen * std::abs(s.ta - s.tb)) / s.scale;
}

EmdHatResult emd_hat_detailed(std::span<const double> a, std::span<const double> b, const DistanceOptions& options) {
    check_inputs(a, b, options);
    Scaled s;
    prepare(a, b, s);
    EmdHatResult out;
    if (s.a.empty()) {
        out.method = "empty";
        return out;
    }
    const double cost = transport_cost(s, options, out.method, out.stats);
    const double pen = options.alpha * static_cast<double>(s.a.size() - 1);
    out.transport = cost / s.scale;
    out.mass_penalty = pen * std::abs(s.ta - s.tb) / s.scale;
    out.value = (cost + pen * std::abs(s.ta - s.tb)) / s.scale;
    gradient(s, pen, out);
    return out;
}

}  // namespace vh

// Histogram distances: input checks, exact scaling, and dispatch of EMD between the fast paths and the simplex.
#include "analysis/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "analysis/emd_line.hpp"
#include "core/error.hpp"

namespace vh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_pair(std::span<const double> a, std::span<const double> b) {
    validate_histogram(a, "A");
    validate_histogram(b, "B");
    if (a.size() != b.size())
        throw UsageError("histograms A and B have different bin counts (" + std::to_string(a.size()) + " and " +
                         std::to_string(b.size()) + ")");
}

// A power of two s with max(a, b) * s in [0.5, 1): scaling by it is exact (no rounding), so results are the same
// as on the raw values except that nothing over- or underflows.
double exact_scale(std::span<const double> a, std::span<const double> b) {
    double mx = 0.0;
    for (double x : a) mx = std::max(mx, x);
    for (double x : b) mx = std::max(mx, x);
    if (mx == 0.0) return 1.0;
    int e = 0;
    std::frexp(mx, &e);
    return std::ldexp(1.0, -e);
}

// One pass over both histograms: totals, the largest value, and whether any value may be NaN, infinite or
// negative. Written so that it vectorises: NaN and infinity show in the totals (a total that is not finite), a
// negative value in the minimum. `bad` can also be set by totals that overflow from finite values; the caller
// re-checks bin by bin (check_pair), which only throws for a real NaN, infinity or negative value.
struct PairScan {
    double ta = 0, tb = 0, mx = 0;
    bool bad = false;
};
PairScan scan_pair(std::span<const double> a, std::span<const double> b) {
    const std::size_t n = std::min(a.size(), b.size());
    const double* pa = a.data();
    const double* pb = b.data();
    double ta[4] = {0, 0, 0, 0}, tb[4] = {0, 0, 0, 0}, mx[4] = {0, 0, 0, 0}, mn[4] = {0, 0, 0, 0};
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4)
        for (int t = 0; t < 4; ++t) {
            const double x = pa[i + t], y = pb[i + t];
            ta[t] += x;
            tb[t] += y;
            const double hi = x > y ? x : y, lo = x < y ? x : y;
            mx[t] = mx[t] > hi ? mx[t] : hi;
            mn[t] = mn[t] < lo ? mn[t] : lo;
        }
    for (; i < n; ++i) {
        const double x = pa[i], y = pb[i];
        ta[0] += x;
        tb[0] += y;
        mx[0] = std::max(mx[0], std::max(x, y));
        mn[0] = std::min(mn[0], std::min(x, y));
    }
    PairScan s;
    s.ta = (ta[0] + ta[1]) + (ta[2] + ta[3]);
    s.tb = (tb[0] + tb[1]) + (tb[2] + tb[3]);
    s.mx = std::max(std::max(mx[0], mx[1]), std::max(mx[2], mx[3]));
    const double lo = std::min(std::min(mn[0], mn[1]), std::min(mn[2], mn[3]));
    s.bad = !std::isfinite(s.ta) || !std::isfinite(s.tb) || !(lo >= 0.0) || a.size() != b.size();
    return s;
}

double scale_for(double mx) {
    if (mx == 0.0) return 1.0;
    int e = 0;
    std::frexp(mx, &e);
    return std::ldexp(1.0, -e);
}

bool needs_scaling(double s) { return s > 0x1p200 || s < 0x1p-200; }

std::string format_value(double x) {
    std::ostringstream os;
    os << x;
    return os.str();
}

}  // namespace

void parse_metric(const std::string& text, DistanceOptions& options) {
    for (const MetricInfo& m : metric_table()) {
        if (!m.takes_p && text == m.name) {
            options.metric = m.metric;
            return;
        }
        const std::string prefix = std::string(m.name) + ":";
        if (m.takes_p && text.rfind(prefix, 0) == 0) {
            const std::string num = text.substr(prefix.size());
            double p = 0.0;
            std::size_t used = 0;
            try {
                p = std::stod(num, &used);
            } catch (const std::out_of_range&) {
                used = 0;
            } catch (const std::invalid_argument&) {
                used = 0;
            }
            if (used == 0 || used != num.size() || !std::isfinite(p) || p < 1.0)
                throw UsageError("--metric " + prefix + "P needs a number P >= 1, got '" + num + "'");
            options.metric = m.metric;
            options.p = p;
            return;
        }
    }
    throw UsageError("unknown metric '" + text + "' (" + metric_choices(", ") + ")");
}

std::string metric_name(const DistanceOptions& options) {
    const MetricInfo& m = metric_info(options.metric);
    return m.takes_p ? std::string(m.name) + ":" + format_value(options.p) : std::string(m.name);
}

EmdSolver parse_emd_solver(const std::string& text) {
    if (text == "auto") return EmdSolver::Auto;
    if (text == "simplex") return EmdSolver::Simplex;
    if (text == "fast") return EmdSolver::Fast;
    throw UsageError("unknown EMD solver '" + text + "' (auto, simplex, fast)");
}

std::string to_string(EmdSolver solver) {
    switch (solver) {
        case EmdSolver::Auto: return "auto";
        case EmdSolver::Simplex: return "simplex";
        case EmdSolver::Fast: return "fast";
    }
    return "?";
}

EmdInit parse_emd_init(const std::string& text) {
    if (text == "vogel") return EmdInit::Vogel;
    if (text == "northwest" || text == "nw") return EmdInit::NorthWest;
    throw UsageError("unknown EMD initial solution '" + text + "' (vogel, northwest)");
}

std::string to_string(EmdInit init) { return init == EmdInit::Vogel ? "vogel" : "northwest"; }

void validate_histogram(std::span<const double> h, const std::string& name) {
    for (std::size_t i = 0; i < h.size(); ++i) {
        const double x = h[i];
        if (std::isnan(x)) throw UsageError("histogram " + name + " has a NaN in bin " + std::to_string(i));
        if (std::isinf(x))
            throw UsageError("histogram " + name + " has an infinite value in bin " + std::to_string(i));
        if (x < 0)
            throw UsageError("histogram " + name + " has a negative value (" + format_value(x) + ") in bin " +
                             std::to_string(i));
    }
}

EmdResult emd_detailed(std::span<const double> a_in, std::span<const double> b_in, const DistanceOptions& options) {
    if (a_in.size() != b_in.size()) check_pair(a_in, b_in);
    PairScan sc = scan_pair(a_in, b_in);
    if (sc.bad) check_pair(a_in, b_in);  // throws with the bin named
    EmdResult out;
    const double s = scale_for(sc.mx);
    std::vector<double> sa, sb;
    std::span<const double> a = a_in, b = b_in;
    double ta = sc.ta, tb = sc.tb;
    if (needs_scaling(s)) {
        // Exact (power of two) rescaling so that nothing over- or underflows; the ratio sum fd / sum f is unchanged.
        sa.resize(a.size());
        sb.resize(b.size());
        for (std::size_t i = 0; i < a.size(); ++i) {
            sa[i] = a[i] * s;
            sb[i] = b[i] * s;
        }
        a = sa;
        b = sb;
        sc = scan_pair(a, b);
        ta = sc.ta;
        tb = sc.tb;
    }
    const double flow = std::min(ta, tb);
    out.flow = needs_scaling(s) ? flow / s : flow;
    if (ta == 0.0 || tb == 0.0) {
        out.method = "empty";
        out.distance = (ta == 0.0 && tb == 0.0) ? 0.0 : kInf;
        return out;
    }
    double cost = 0.0;
    if (options.solver == EmdSolver::Simplex) {
        std::vector<double> xs, pa, ys, pb;
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (a[i] > 0) {
                xs.push_back(static_cast<double>(i));
                pa.push_back(a[i]);
            }
            if (b[i] > 0) {
                ys.push_back(static_cast<double>(i));
                pb.push_back(b[i]);
            }
        }
        TransportOptions topt;
        topt.init = options.init;
        const TransportSolution sol = transport_simplex_line(xs, pa, ys, pb, topt);
        out.method = "simplex";
        out.stats = sol.stats;
        cost = sol.cost;
    } else {
        // Equal mass up to the rounding of the two sums: the CDF form; otherwise exact partial matching.
        const double tol = 4.0 * std::numeric_limits<double>::epsilon() * static_cast<double>(a.size() + 1);
        if (std::abs(ta - tb) <= tol * std::max(ta, tb)) {
            out.method = "cdf";
            cost = line_transport_cost_equal(a, b);
        } else {
            out.method = "line-partial";
            cost = line_transport_cost_partial(a, b, ta, tb);
        }
    }
    out.distance = cost / flow;
    return out;
}

double emd(std::span<const double> a, std::span<const double> b, const DistanceOptions& options) {
    return emd_detailed(a, b, options).distance;
}

namespace {

// The bin-by-bin and cumulative metrics on exactly scaled copies a, b (scale s): each returns the distance of the
// unscaled histograms.
double l1_distance(std::span<const double> a, std::span<const double> b, double s, const DistanceOptions&) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i]);
    return sum / s;
}

double l2_distance(std::span<const double> a, std::span<const double> b, double s, const DistanceOptions&) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(sum) / s;
}

double lp_distance(std::span<const double> a, std::span<const double> b, double s, const DistanceOptions& options) {
    if (!(options.p >= 1.0) || !std::isfinite(options.p)) throw UsageError("lp metric needs p >= 1");
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += std::pow(std::abs(a[i] - b[i]), options.p);
    return std::pow(sum, 1.0 / options.p) / s;
}

double intersection_distance(std::span<const double> a, std::span<const double> b, double, const DistanceOptions&) {
    double inter = 0.0, tb = 0.0, ta = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        inter += std::min(a[i], b[i]);
        tb += b[i];
        ta += a[i];
    }
    if (tb == 0.0) return ta == 0.0 ? 0.0 : 1.0;
    return std::clamp(1.0 - inter / tb, 0.0, 1.0);
}

double quadratic_distance(std::span<const double> a, std::span<const double> b, double s, const DistanceOptions&) {
    // z^T A z with a_ij = 1 - |i-j|/D, D = n-1, equals (1/D) sum_t (sum of z over window [t, t+D-1])^2 over
    // all windows meeting [0, n-1]: a sum of squares, so never negative and free of cancellation.
    const std::size_t n = a.size();
    if (n == 0) return 0.0;
    std::vector<double> z(n);
    for (std::size_t i = 0; i < n; ++i) z[i] = a[i] - b[i];
    if (n == 1) return std::abs(z[0]) / s;
    const long D = static_cast<long>(n) - 1;
    std::vector<double> pre(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) pre[i + 1] = pre[i] + z[i];
    double sum = 0.0;
    for (long t = -(D - 1); t <= D; ++t) {
        const long lo = std::max(0L, t), hi = std::min(D, t + D - 1);
        const double w = pre[hi + 1] - pre[lo];
        sum += w * w;
    }
    return std::sqrt(sum / static_cast<double>(D)) / s;
}

double match_distance(std::span<const double> a, std::span<const double> b, double s, const DistanceOptions&) {
    double ca = 0.0, cb = 0.0, sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ca += a[i];
        cb += b[i];
        sum += std::abs(ca - cb);
    }
    return sum / s;
}

// EMD scales and checks its inputs itself.
double emd_distance(std::span<const double> a, std::span<const double> b, const DistanceOptions& options) {
    return emd(a, b, options);
}

// Exactly scaled copies (every remaining metric is homogeneous of degree 1, intersection of degree 0), then `f`.
template <double (*f)(std::span<const double>, std::span<const double>, double, const DistanceOptions&)>
double on_scaled_copies(std::span<const double> a_in, std::span<const double> b_in, const DistanceOptions& options) {
    check_pair(a_in, b_in);
    const std::size_t n = a_in.size();
    const double s = exact_scale(a_in, b_in);
    std::vector<double> a(n), b(n);
    for (std::size_t i = 0; i < n; ++i) {
        a[i] = a_in[i] * s;
        b[i] = b_in[i] * s;
    }
    return f(a, b, s, options);
}

// THE list of metrics: parsing, names, --help of `distance` and `optimize`, and errors all read it. A new metric
// is one enum value (distance.hpp) and one row here with its function.
const MetricInfo kMetrics[] = {
    {Metric::Emd, "emd", false, "earth mover's distance in bins (partial matching when the masses differ)",
     emd_distance},
    {Metric::L1, "l1", false, "sum |a_i - b_i|", on_scaled_copies<l1_distance>},
    {Metric::L2, "l2", false, "sqrt(sum (a_i - b_i)^2)", on_scaled_copies<l2_distance>},
    {Metric::Lp, "lp", true, "(sum |a_i - b_i|^P)^(1/P), P >= 1", on_scaled_copies<lp_distance>},
    {Metric::Intersection, "intersection", false, "1 - sum min(a_i, b_i) / sum b_i",
     on_scaled_copies<intersection_distance>},
    {Metric::Quadratic, "quadratic", false, "sqrt(z^T A z), z = a - b, a_ij = 1 - |i-j|/(B-1)",
     on_scaled_copies<quadratic_distance>},
    {Metric::Match, "match", false, "sum |A_i - B_i| of the cumulative sums", on_scaled_copies<match_distance>},
};

}  // namespace

std::span<const MetricInfo> metric_table() { return kMetrics; }

const MetricInfo& metric_info(Metric metric) {
    for (const MetricInfo& m : kMetrics)
        if (m.metric == metric) return m;
    throw Error("internal: metric missing from the metric table");
}

std::string metric_choices(const std::string& separator) {
    std::string out;
    for (const MetricInfo& m : kMetrics) {
        if (!out.empty()) out += separator;
        out += m.name;
        if (m.takes_p) out += ":P";
    }
    return out;
}

double distance(std::span<const double> a, std::span<const double> b, const DistanceOptions& options) {
    return metric_info(options.metric).compute(a, b, options);
}

}  // namespace vh

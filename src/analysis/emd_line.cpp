// EMD fast paths on a line: CDF difference for equal mass; for partial matching a primal slope trick (sorted array),
// with the dual greedy (1-Lipschitz potential >= 0, pairing heap) as the O(n log n) worst-case and ill-conditioned path.
#include "analysis/emd_line.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace vh {

// sum_{i < n-1} |D_i|, D the running sum of p - q. The prefix sum is split into four blocks run as independent
// chains (a blocked parallel prefix), so the loop is not bound by the latency of one chain of additions.
double line_transport_cost_equal(std::span<const double> p, std::span<const double> q) {
    const std::size_t n = std::min(p.size(), q.size());
    if (n <= 1) return 0.0;
    const std::size_t nb = n / 4, b1 = nb, b2 = 2 * nb, b3 = 3 * nb;
    double s0 = 0, s1 = 0, s2 = 0;
    for (std::size_t j = 0; j < nb; ++j) {
        s0 += p[j] - q[j];
        s1 += p[b1 + j] - q[b1 + j];
        s2 += p[b2 + j] - q[b2 + j];
    }
    double d0 = 0, d1 = s0, d2 = s0 + s1, d3 = s0 + s1 + s2;
    double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
    for (std::size_t j = 0; j < nb; ++j) {
        d0 += p[j] - q[j];
        d1 += p[b1 + j] - q[b1 + j];
        d2 += p[b2 + j] - q[b2 + j];
        d3 += p[b3 + j] - q[b3 + j];
        a0 += d0 < 0 ? -d0 : d0;
        a1 += d1 < 0 ? -d1 : d1;
        a2 += d2 < 0 ? -d2 : d2;
        a3 += d3 < 0 ? -d3 : d3;
    }
    for (std::size_t i = 4 * nb; i < n; ++i) {
        d3 += p[i] - q[i];
        a3 += d3 < 0 ? -d3 : d3;
    }
    // The last running sum (the difference of the totals) is not an edge of the line.
    const double sum = (a0 + a1) + (a2 + a3) - (d3 < 0 ? -d3 : d3);
    return sum > 0 ? sum : 0.0;
}

namespace {

// A pairing heap over array nodes: O(1) insert (the common case in the greedy), amortised O(log n) delete-min.
struct PairingHeap {
    struct Node {
        double key;  // C_k = P_{<k} - Q_{<k}
        std::uint32_t k;
        std::int32_t child, sib;
        std::uint32_t cap;
    };
    std::vector<Node> nodes;
    std::vector<std::int32_t> scratch;
    std::int32_t root = -1;

    static bool less(const Node& a, const Node& b) { return a.key < b.key || (a.key == b.key && a.k < b.k); }
    std::int32_t link(std::int32_t x, std::int32_t y) {
        if (less(nodes[y], nodes[x])) std::swap(x, y);
        nodes[y].sib = nodes[x].child;
        nodes[x].child = y;
        return x;
    }
    void reset(std::size_t n) {
        nodes.clear();
        nodes.reserve(n);
        root = -1;
    }
    void push(double key, std::uint32_t k) {
        const auto id = static_cast<std::int32_t>(nodes.size());
        nodes.push_back({key, k, -1, -1, 2});
        root = root < 0 ? id : link(root, id);
    }
    void pop() {
        scratch.clear();
        std::int32_t c = nodes[root].child;
        while (c >= 0) {
            const std::int32_t a = c, b = nodes[a].sib;
            nodes[a].sib = -1;
            if (b < 0) {
                scratch.push_back(a);
                break;
            }
            c = nodes[b].sib;
            nodes[b].sib = -1;
            scratch.push_back(link(a, b));
        }
        std::int32_t r = -1;
        for (auto it = scratch.rbegin(); it != scratch.rend(); ++it) r = r < 0 ? *it : link(r, *it);
        root = r;
    }
};

}  // namespace

// The dual of the partial problem (p the lighter side): maximise sum_i (p_i - q_i) phi_i over integer phi with
// phi_i >= 0 and |phi_{i+1} - phi_i| <= 1. Writing phi_i = phi_0 + sum_{k<=i} delta_k, the objective is
// phi_0 T_0 + sum_k delta_k T_k with T_k = sum_{i>=k} (p_i - q_i), T_0 = -(Q - P) = -E. The unconstrained optimum
// is delta_k = sign(T_k) (+1 when T_k >= 0); phi >= 0 is then restored at least cost: whenever the walk would go
// below 0, buy one unit of height, either phi_0 += 1 (cost E) or raise an earlier down step k (cost |T_k| per
// unit, at most 2 units). Buying the cheapest available unit when needed is optimal (nested prefix covering).
// |T_k| < E exactly when P_{<k} < Q_{<k}, and |T_k| orders like C_k = P_{<k} - Q_{<k}; these comparisons use
// prefix sums of p and q separately so a tiny p next to a huge q is still ordered correctly. The value is then
// evaluated as sum (p_i - q_i) phi_i, with no cancellation against the (possibly huge) T_k.
// `phi_out` (when not null, n values) receives the optimal phi; EMD-hat's gradient is built from it (emd_hat.cpp).
namespace {
double potential_greedy(std::span<const double> p, std::span<const double> q, double P, double Q, double* phi_out) {
    const std::size_t n = std::min(p.size(), q.size());
    if (n <= 1) {
        if (phi_out && n == 1) phi_out[0] = 0.0;
        return 0.0;
    }
    if (P > Q) {
        std::swap(p, q);
        std::swap(P, Q);
    }
    thread_local std::vector<std::int8_t> delta;  // final delta_k
    thread_local PairingHeap heap;
    delta.resize(n);
    heap.reset(n);
    // Suffix sums of p and q kept apart: exactly 0 where nothing lies beyond, and a tiny p suffix still compares
    // correctly with a huge q suffix.
    {
        double sp = 0.0, sq = 0.0;
        for (std::size_t k = n - 1; k >= 1; --k) {
            sp += p[k];
            sq += q[k];
            delta[k] = sp < sq ? -1 : 1;
        }
    }
    double pp = 0.0, qp = 0.0;
    long level = 0, phi0 = 0;
    for (std::size_t k = 1; k < n; ++k) {
        pp += p[k - 1];
        qp += q[k - 1];
        if (delta[k] > 0) {  // T_k >= 0: step up for free
            ++level;
            continue;
        }
        --level;
        if (pp < qp) heap.push(pp - qp, static_cast<std::uint32_t>(k));
        if (level < 0) {
            if (heap.root >= 0) {
                auto& top = heap.nodes[heap.root];
                ++delta[top.k];
                if (--top.cap == 0) heap.pop();
            } else {
                ++phi0;
            }
            level = 0;
        }
    }
    double phi = static_cast<double>(phi0);
    if (phi_out) {
        double h = phi;
        phi_out[0] = h;
        for (std::size_t i = 1; i < n; ++i) phi_out[i] = h += delta[i];
    }
    double v0 = (p[0] - q[0]) * phi, v1 = 0.0;
    std::size_t k = 1;
    for (; k + 1 < n; k += 2) {
        phi += delta[k];
        v1 += (p[k] - q[k]) * phi;
        phi += delta[k + 1];
        v0 += (p[k + 1] - q[k + 1]) * phi;
    }
    for (; k < n; ++k) {
        phi += delta[k];
        v1 += (p[k] - q[k]) * phi;
    }
    const double v = v0 + v1;
    return v > 0 ? v : 0.0;
}
}  // namespace

double line_transport_cost_partial_potential(std::span<const double> p, std::span<const double> q, double P, double Q) {
    return potential_greedy(p, q, P, Q, nullptr);
}

double line_transport_potential_partial(std::span<const double> p, std::span<const double> q, double P, double Q,
                                        std::span<double> phi) {
    return potential_greedy(p, q, P, Q, phi.size() >= std::min(p.size(), q.size()) ? phi.data() : nullptr);
}

namespace {

// The primal slope trick (docs/distances.md): p the lighter side. a_k = sum_{i<=k} (q_i - p_i) is the excess of
// capacity over supply up to bin k. The optimal cost is the L1 isotonic regression of a_0..a_{n-2} onto
// non-decreasing sequences with values in [0, E], E = a_{n-1} = Q - P, computed with one multiset L of breakpoints
// (floor: infinitely many zeros). Per bin: cost += max(L) - a when positive; then "pop max, push max(a,0) twice"
// if max(L) > a, else "push a". L is a sorted array (ascending, g[0] = 0 the floor): both cases are one insertion
// of f = max(a,0) twice below the elements greater than f, the max dropping off the top when it was one of them.
// The final cost adds sum over L of max(s - E, 0). Returns -1 when more than `budget` element shifts would be
// needed (the caller then uses the O(n log n) potential greedy), so the worst case stays O(n log n).
double slope_trick_partial(const double* p, const double* q, std::size_t n, std::size_t budget) {
    thread_local std::vector<double> store;
    if (store.size() < n + 4) store.resize(n + 4);
    double* g = store.data();
    g[0] = 0.0;
    std::size_t t = 1, shifts = 0;
    double a = 0.0, cost = 0.0;
    for (std::size_t k = 0; k + 1 < n; ++k) {
        a += q[k] - p[k];
        const double f = std::max(a, 0.0);
        // max(L) - a is > 0 exactly when the max is popped (with a < 0 the max may be the floor, 0). std::max, not a
        // branch: the outcome is as good as random.
        cost += std::max(g[t - 1] - a, 0.0);
        std::size_t j = t - 1;
        while (g[j] > f) {  // the floor g[0] = 0 <= f stops it
            g[j + 2] = g[j];
            --j;
        }
        g[j + 1] = f;
        g[j + 2] = f;  // beyond the new size when nothing was popped: harmless
        ++t;
        shifts += t - 2 - j;
        if (shifts > budget) return -1.0;
    }
    a += q[n - 1] - p[n - 1];  // = E, by the same running sum
    double c0 = 0.0, c1 = 0.0;
    std::size_t i = 1;
    for (; i + 1 < t; i += 2) {
        c0 += std::max(g[i] - a, 0.0);
        c1 += std::max(g[i + 1] - a, 0.0);
    }
    for (; i < t; ++i) {
        c0 += std::max(g[i] - a, 0.0);
    }
    return cost + (c0 + c1);
}

}  // namespace

double line_transport_cost_partial(std::span<const double> p, std::span<const double> q, double P, double Q) {
    const std::size_t n = std::min(p.size(), q.size());
    if (n <= 1) return 0.0;
    if (P > Q) {
        std::swap(p, q);
        std::swap(P, Q);
    }
    // The slope trick works with the running excess a_k and differences of its values, so its absolute error is
    // about n * eps * Q; relative to the cost (which scales with P) that is fine while Q / P is moderate. Past
    // kMaxRatio, and when the multiset work exceeds the budget, the potential greedy (separate prefix sums of p and
    // q, cancellation-free value) is used.
    constexpr double kMaxRatio = 1024.0;
    if (Q <= kMaxRatio * P) {
        const double c = slope_trick_partial(p.data(), q.data(), n, 24 * n + 1024);
        if (c >= 0.0) return c;
    }
    return line_transport_cost_partial_potential(p, q, P, Q);
}

double line_transport_cost_partial(std::span<const double> p, std::span<const double> q) {
    const std::size_t n = std::min(p.size(), q.size());
    double P = 0.0, Q = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        P += p[i];
        Q += q[i];
    }
    return line_transport_cost_partial(p, q, P, Q);
}

}  // namespace vh

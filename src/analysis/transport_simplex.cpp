// Transportation simplex: NW-corner or Vogel start, MODI potentials on a spanning-tree basis, Dantzig pricing, Bland anti-cycling.
#include "analysis/transport_simplex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace vh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The two smallest costs seen from one line (row or column) and the cell giving the smallest.
struct MinPair {
    double c1 = kInf, c2 = kInf;
    int arg = -1;
    void offer(double c, int k) {
        if (c < c1) {
            c2 = c1;
            c1 = c;
            arg = k;
        } else if (c < c2) {
            c2 = c;
        }
    }
};

// Problem layout shared by the policies: real rows [0, nr), optional dummy row nr; same for columns.
struct Shape {
    int nr = 0, mr = 0;
    bool dummy_row = false, dummy_col = false;
    int n() const { return nr + (dummy_row ? 1 : 0); }
    int m() const { return mr + (dummy_col ? 1 : 0); }
};

// Arbitrary cost matrix; O(n*m) pricing.
struct DensePolicy {
    Shape s;
    std::span<const double> c;
    double tol = 1e-12;
    double cost(int i, int j) const {
        if (i >= s.nr || j >= s.mr) return 0.0;
        return c[static_cast<std::size_t>(i) * s.mr + j];
    }
    void price(const double* u, const double* v, int& bi, int& bj, double& br) const {
        br = kInf;
        const int n = s.n(), m = s.m();
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < m; ++j) {
                const double r = cost(i, j) - u[i] - v[j];
                if (r < br) {
                    br = r;
                    bi = i;
                    bj = j;
                }
            }
    }
    void vogel(const char* ra, const char* ca, MinPair* rows, MinPair* cols) const {
        const int n = s.n(), m = s.m();
        for (int i = 0; i < n; ++i) rows[i] = {};
        for (int j = 0; j < m; ++j) cols[j] = {};
        for (int i = 0; i < n; ++i) {
            if (!ra[i]) continue;
            for (int j = 0; j < m; ++j) {
                if (!ca[j]) continue;
                const double cc = cost(i, j);
                rows[i].offer(cc, j);
                cols[j].offer(cc, i);
            }
        }
    }
};

// Cost |x_i - y_j| with sorted positions: O(n + m) pricing by prefix/suffix minima, O(n + m) Vogel rounds.
struct LinePolicy {
    Shape s;
    std::span<const double> xs, ys;
    double tol = 1e-9;
    std::vector<int> split;  // per real row: first real column with y > x
    mutable std::vector<double> pm, sm;
    mutable std::vector<int> pa, sa, alive_c, alive_r;

    void setup() {
        split.resize(s.nr);
        int k = 0;
        for (int i = 0; i < s.nr; ++i) {
            while (k < s.mr && ys[k] <= xs[i]) ++k;
            split[i] = k;
        }
        pm.resize(s.mr);
        sm.resize(s.mr);
        pa.resize(s.mr);
        sa.resize(s.mr);
        double span = 1.0;
        if (s.nr > 0 && s.mr > 0)
            span += std::max(std::abs(xs[s.nr - 1] - ys[0]), std::abs(ys[s.mr - 1] - xs[0]));
        tol = 1e-9 * span;
    }
    double cost(int i, int j) const {
        if (i >= s.nr || j >= s.mr) return 0.0;
        return std::abs(xs[i] - ys[j]);
    }
    void price(const double* u, const double* v, int& bi, int& bj, double& br) const {
        br = kInf;
        const int mr = s.mr, nr = s.nr;
        if (mr > 0) {
            double best = kInf;
            int arg = 0;
            for (int j = 0; j < mr; ++j) {
                const double t = -ys[j] - v[j];
                if (t < best) {
                    best = t;
                    arg = j;
                }
                pm[j] = best;
                pa[j] = arg;
            }
            best = kInf;
            for (int j = mr - 1; j >= 0; --j) {
                const double t = ys[j] - v[j];
                if (t < best) {
                    best = t;
                    arg = j;
                }
                sm[j] = best;
                sa[j] = arg;
            }
            for (int i = 0; i < nr; ++i) {
                const int k = split[i];
                if (k > 0) {
                    const double r = xs[i] + pm[k - 1] - u[i];
                    if (r < br) {
                        br = r;
                        bi = i;
                        bj = pa[k - 1];
                    }
                }
                if (k < mr) {
                    const double r = sm[k] - xs[i] - u[i];
                    if (r < br) {
                        br = r;
                        bi = i;
                        bj = sa[k];
                    }
                }
            }
        }
        if (s.dummy_col)
            for (int i = 0; i < nr; ++i) {
                const double r = -u[i] - v[mr];
                if (r < br) {
                    br = r;
                    bi = i;
                    bj = mr;
                }
            }
        if (s.dummy_row)
            for (int j = 0; j < mr; ++j) {
                const double r = -u[nr] - v[j];
                if (r < br) {
                    br = r;
                    bi = nr;
                    bj = j;
                }
            }
    }
    // Two cheapest alive lines for each alive line: the two nearest on each side, plus the dummy at cost 0.
    void vogel(const char* ra, const char* ca, MinPair* rows, MinPair* cols) const {
        const int nr = s.nr, mr = s.mr;
        alive_c.clear();
        alive_r.clear();
        for (int j = 0; j < mr; ++j)
            if (ca[j]) alive_c.push_back(j);
        for (int i = 0; i < nr; ++i)
            if (ra[i]) alive_r.push_back(i);
        const bool drow = s.dummy_row && ra[nr];
        const bool dcol = s.dummy_col && ca[mr];
        const int nc = static_cast<int>(alive_c.size()), nrr = static_cast<int>(alive_r.size());
        int k = 0;
        for (int i : alive_r) {
            MinPair mp;
            while (k < nc && ys[alive_c[k]] <= xs[i]) ++k;
            for (int t = k - 2; t <= k + 1; ++t)
                if (t >= 0 && t < nc) mp.offer(std::abs(xs[i] - ys[alive_c[t]]), alive_c[t]);
            if (dcol) mp.offer(0.0, mr);
            rows[i] = mp;
        }
        k = 0;
        for (int j : alive_c) {
            MinPair mp;
            while (k < nrr && xs[alive_r[k]] < ys[j]) ++k;
            for (int t = k - 2; t <= k + 1; ++t)
                if (t >= 0 && t < nrr) mp.offer(std::abs(xs[alive_r[t]] - ys[j]), alive_r[t]);
            if (drow) mp.offer(0.0, nr);
            cols[j] = mp;
        }
        if (drow) {
            MinPair mp;
            for (int t = 0; t < std::min(nc, 2); ++t) mp.offer(0.0, alive_c[t]);
            rows[nr] = mp;
        }
        if (dcol) {
            MinPair mp;
            for (int t = 0; t < std::min(nrr, 2); ++t) mp.offer(0.0, alive_r[t]);
            cols[mr] = mp;
        }
    }
};

template <class Policy>
class Solver {
public:
    Solver(const Policy& policy, std::vector<double> a, std::vector<double> b, const TransportOptions& options)
        : P_(policy), opt_(options), n_(policy.s.n()), m_(policy.s.m()), N_(n_ + m_), a_(std::move(a)),
          b_(std::move(b)) {}

    TransportSolution run() {
        TransportSolution out;
        out.stats.rows = n_;
        out.stats.cols = m_;
        if (n_ == 0 || m_ == 0) return out;
        adj_.assign(N_, {});
        cells_.reserve(N_ - 1);
        if (opt_.init == EmdInit::Vogel)
            init_vogel();
        else
            init_northwest();
        if (static_cast<int>(cells_.size()) != N_ - 1) throw Error("transport simplex: initial basis has the wrong size");
        build_tree();
        const std::int64_t limit = 20LL * N_ * N_ + 100000;
        int degenerate_run = 0;
        bool bland = false;
        while (true) {
            int ei = -1, ej = -1;
            double r = 0.0;
            if (bland)
                bland_entering(ei, ej, r);
            else
                P_.price(pot_.data(), pot_.data() + n_, ei, ej, r);
            if (!(r < -P_.tol)) break;
            const bool degenerate = pivot(ei, ej, r);
            ++out.stats.pivots;
            if (bland) ++out.stats.bland_pivots;
            if (degenerate) {
                ++out.stats.degenerate_pivots;
                if (++degenerate_run >= opt_.degenerate_limit) bland = true;
            } else {
                degenerate_run = 0;
                bland = false;
            }
            if (out.stats.pivots > limit) throw Error("transport simplex: no convergence after " + std::to_string(limit) + " pivots");
        }
        for (const Cell& c : cells_) {
            if (c.i >= P_.s.nr || c.j >= P_.s.mr) continue;
            out.cost += c.f * P_.cost(c.i, c.j);
            out.flow += c.f;
            if (opt_.want_flows && c.f > 0) out.flows.push_back({c.i, c.j, c.f});
        }
        return out;
    }

private:
    struct Cell {
        int i, j;
        double f;
    };

    void add_cell(int i, int j, double f) {
        const int id = static_cast<int>(cells_.size());
        cells_.push_back({i, j, f});
        adj_[i].push_back(id);
        adj_[n_ + j].push_back(id);
    }

    // North-west corner: walk from (0,0) to (n-1,m-1), one line exhausted per step (rows first on ties).
    void init_northwest() {
        std::vector<double> a = a_, b = b_;
        int i = 0, j = 0;
        while (true) {
            const double x = std::min(a[i], b[j]);
            add_cell(i, j, x);
            if (i == n_ - 1 && j == m_ - 1) break;
            const bool row_done = a[i] <= b[j];
            a[i] -= x;
            b[j] -= x;
            if ((row_done && i < n_ - 1) || j == m_ - 1)
                ++i;
            else
                ++j;
        }
    }

    // Vogel's approximation: allocate at the cheapest cell of the line with the largest penalty.
    void init_vogel() {
        std::vector<double> a = a_, b = b_;
        std::vector<char> ra(n_, 1), ca(m_, 1);
        std::vector<MinPair> rows(n_), cols(m_);
        int alive_r = n_, alive_c = m_;
        while (true) {
            if (alive_r == 1) {
                const int i = static_cast<int>(std::find(ra.begin(), ra.end(), 1) - ra.begin());
                for (int j = 0; j < m_; ++j)
                    if (ca[j]) add_cell(i, j, b[j]);
                break;
            }
            if (alive_c == 1) {
                const int j = static_cast<int>(std::find(ca.begin(), ca.end(), 1) - ca.begin());
                for (int i = 0; i < n_; ++i)
                    if (ra[i]) add_cell(i, j, a[i]);
                break;
            }
            P_.vogel(ra.data(), ca.data(), rows.data(), cols.data());
            double best_pen = -1.0, best_c = kInf;
            int bi = -1, bj = -1;
            for (int i = 0; i < n_; ++i) {
                if (!ra[i]) continue;
                const double pen = rows[i].c2 - rows[i].c1;
                if (pen > best_pen || (pen == best_pen && rows[i].c1 < best_c)) {
                    best_pen = pen;
                    best_c = rows[i].c1;
                    bi = i;
                    bj = rows[i].arg;
                }
            }
            for (int j = 0; j < m_; ++j) {
                if (!ca[j]) continue;
                const double pen = cols[j].c2 - cols[j].c1;
                if (pen > best_pen || (pen == best_pen && cols[j].c1 < best_c)) {
                    best_pen = pen;
                    best_c = cols[j].c1;
                    bi = cols[j].arg;
                    bj = j;
                }
            }
            const double x = std::min(a[bi], b[bj]);
            add_cell(bi, bj, x);
            if (a[bi] <= b[bj]) {
                b[bj] -= a[bi];
                a[bi] = 0.0;
                ra[bi] = 0;
                --alive_r;
            } else {
                a[bi] -= b[bj];
                b[bj] = 0.0;
                ca[bj] = 0;
                --alive_c;
            }
        }
    }

    int other_end(int node, const Cell& c) const { return node < n_ ? n_ + c.j : c.i; }

    // Potentials u (rows), v (columns) with u_i + v_j = c_ij on basic cells, by BFS from row 0 (u_0 = 0).
    void build_tree() {
        parent_.assign(N_, -1);
        pcell_.assign(N_, -1);
        depth_.assign(N_, 0);
        pot_.assign(N_, 0.0);
        queue_.resize(N_);
        std::vector<char> seen(N_, 0);
        int head = 0, tail = 0;
        queue_[tail++] = 0;
        seen[0] = 1;
        while (head < tail) {
            const int x = queue_[head++];
            for (int id : adj_[x]) {
                const Cell& c = cells_[id];
                const int y = other_end(x, c);
                if (seen[y]) continue;
                seen[y] = 1;
                parent_[y] = x;
                pcell_[y] = id;
                depth_[y] = depth_[x] + 1;
                pot_[y] = P_.cost(c.i, c.j) - pot_[x];
                queue_[tail++] = y;
            }
        }
        if (tail != N_) throw Error("transport simplex: the initial basis is not a spanning tree");
    }

    // Bland's rule: the first cell in row-major order with a negative reduced cost.
    void bland_entering(int& ei, int& ej, double& r) const {
        r = 0.0;
        for (int i = 0; i < n_; ++i)
            for (int j = 0; j < m_; ++j) {
                const double rr = P_.cost(i, j) - pot_[i] - pot_[n_ + j];
                if (rr < -P_.tol) {
                    ei = i;
                    ej = j;
                    r = rr;
                    return;
                }
            }
    }

    // One pivot with entering cell (ei, ej) of reduced cost r < 0. Returns whether it was degenerate.
    bool pivot(int ei, int ej, double r) {
        (void)r;
        path_x_.clear();
        path_y_.clear();
        int x = n_ + ej, y = ei;
        while (depth_[x] > depth_[y]) {
            path_x_.push_back(pcell_[x]);
            x = parent_[x];
        }
        while (depth_[y] > depth_[x]) {
            path_y_.push_back(pcell_[y]);
            y = parent_[y];
        }
        while (x != y) {
            path_x_.push_back(pcell_[x]);
            x = parent_[x];
            path_y_.push_back(pcell_[y]);
            y = parent_[y];
        }
        // Cycle: entering (+), then the tree path from column ej to row ei: -, +, -, ...
        const int lx = static_cast<int>(path_x_.size()), ly = static_cast<int>(path_y_.size());
        const int len = lx + ly;
        auto at = [&](int k) { return k < lx ? path_x_[k] : path_y_[ly - 1 - (k - lx)]; };
        double theta = kInf;
        int leave = -1, leave_pos = -1;
        long long leave_key = 0;
        for (int k = 0; k < len; k += 2) {
            const int id = at(k);
            const Cell& c = cells_[id];
            const long long key = static_cast<long long>(c.i) * m_ + c.j;
            if (c.f < theta || (c.f == theta && key < leave_key)) {
                theta = c.f;
                leave = id;
                leave_pos = k;
                leave_key = key;
            }
        }
        for (int k = 0; k < len; ++k) {
            Cell& c = cells_[at(k)];
            if (k % 2 == 0)
                c.f -= theta;
            else
                c.f += theta;
        }
        // Which endpoint of the entering cell hangs below the leaving cell (and must be re-hung).
        const bool below_is_col = leave_pos < lx;
        const int s = below_is_col ? n_ + ej : ei;
        const int outside = below_is_col ? ei : n_ + ej;
        // Replace the leaving cell by the entering one in the basis.
        Cell& lc = cells_[leave];
        auto erase = [&](int node) {
            auto& v = adj_[node];
            auto it = std::find(v.begin(), v.end(), leave);
            *it = v.back();
            v.pop_back();
        };
        erase(lc.i);
        erase(n_ + lc.j);
        lc = {ei, ej, theta};
        adj_[ei].push_back(leave);
        adj_[n_ + ej].push_back(leave);
        // Re-hang the cut subtree from the entering cell and recompute its potentials.
        parent_[s] = outside;
        pcell_[s] = leave;
        depth_[s] = depth_[outside] + 1;
        pot_[s] = P_.cost(ei, ej) - pot_[outside];
        int head = 0, tail = 0;
        queue_[tail++] = s;
        while (head < tail) {
            const int u = queue_[head++];
            for (int id : adj_[u]) {
                if (id == pcell_[u]) continue;
                const Cell& c = cells_[id];
                const int w = other_end(u, c);
                parent_[w] = u;
                pcell_[w] = id;
                depth_[w] = depth_[u] + 1;
                pot_[w] = P_.cost(c.i, c.j) - pot_[u];
                queue_[tail++] = w;
            }
        }
        return theta == 0.0;
    }

    const Policy& P_;
    TransportOptions opt_;
    int n_, m_, N_;
    std::vector<double> a_, b_;
    std::vector<Cell> cells_;
    std::vector<std::vector<int>> adj_;
    std::vector<int> parent_, pcell_, depth_, queue_, path_x_, path_y_;
    std::vector<double> pot_;
};

void check_masses(std::span<const double> v, const char* what) {
    for (std::size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]) || v[i] < 0)
            throw UsageError(std::string("transport simplex: ") + what + " " + std::to_string(i) +
                             " is negative or not finite");
}

// Fills the masses of the balanced problem (dummy last) and the shape.
void balance(std::span<const double> supply, std::span<const double> demand, Shape& s, std::vector<double>& a,
             std::vector<double>& b) {
    check_masses(supply, "supply");
    check_masses(demand, "demand");
    s.nr = static_cast<int>(supply.size());
    s.mr = static_cast<int>(demand.size());
    double sa = 0, sb = 0;
    for (double x : supply) sa += x;
    for (double x : demand) sb += x;
    a.assign(supply.begin(), supply.end());
    b.assign(demand.begin(), demand.end());
    if (sa < sb) {
        s.dummy_row = true;
        a.push_back(sb - sa);
    } else if (sb < sa) {
        s.dummy_col = true;
        b.push_back(sa - sb);
    }
}

}  // namespace

TransportSolution transport_simplex_line(std::span<const double> xs, std::span<const double> supply,
                                         std::span<const double> ys, std::span<const double> demand,
                                         const TransportOptions& options) {
    if (xs.size() != supply.size() || ys.size() != demand.size())
        throw UsageError("transport simplex: positions and masses differ in length");
    if (!std::is_sorted(xs.begin(), xs.end()) || !std::is_sorted(ys.begin(), ys.end()))
        throw UsageError("transport simplex: positions must be sorted");
    LinePolicy p;
    std::vector<double> a, b;
    balance(supply, demand, p.s, a, b);
    p.xs = xs;
    p.ys = ys;
    p.setup();
    if (p.s.nr == 0 || p.s.mr == 0) return {};
    Solver<LinePolicy> solver(p, std::move(a), std::move(b), options);
    return solver.run();
}

TransportSolution transport_simplex_dense(std::span<const double> supply, std::span<const double> demand,
                                          std::span<const double> cost, const TransportOptions& options) {
    if (cost.size() != supply.size() * demand.size())
        throw UsageError("transport simplex: the cost matrix is not supply x demand");
    DensePolicy p;
    std::vector<double> a, b;
    balance(supply, demand, p.s, a, b);
    p.c = cost;
    double cmax = 0;
    for (double c : cost) {
        if (!std::isfinite(c) || c < 0) throw UsageError("transport simplex: costs must be finite and >= 0");
        cmax = std::max(cmax, c);
    }
    p.tol = 1e-9 * std::max(cmax, 1e-300);
    if (p.s.nr == 0 || p.s.mr == 0) return {};
    Solver<DensePolicy> solver(p, std::move(a), std::move(b), options);
    return solver.run();
}

}  // namespace vh

// Shared cases of the transportation tests (transport_simplex_test, emd_line_test, distance_test): an independent
// brute-force transportation solver, random histograms and option builders.
#pragma once

#include <algorithm>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "analysis/distance.hpp"

namespace vh::test {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Brute force: the minimum over all vertices of the balanced transportation polytope (each a spanning tree of
// n+m-1 cells whose unique flow is >= 0). The dummy (zero cost) is added here, independently of the solver.
inline double brute_force_partial(std::vector<double> a, std::vector<double> b, std::vector<double> cost) {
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

inline std::vector<double> random_hist(std::mt19937_64& rng, int n, double zero_share = 0.3, double scale = 1.0) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> h(n);
    for (double& x : h) x = u(rng) < zero_share ? 0.0 : u(rng) * scale;
    return h;
}

inline double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

inline DistanceOptions with_solver(EmdSolver s, EmdInit init = EmdInit::NorthWest) {
    DistanceOptions o;
    o.solver = s;
    o.init = init;
    return o;
}
}  // namespace vh::test

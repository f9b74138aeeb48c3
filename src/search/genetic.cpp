// The genetic algorithm (docs/semantics.md, TF search) with a seeded, library-independent RNG (search/random.hpp).
#include "search/genetic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "search/random.hpp"

namespace vh {

Crossover parse_crossover(const std::string& text) {
    if (text == "one-point" || text == "1" || text == "one") return Crossover::OnePoint;
    if (text == "two-point" || text == "2" || text == "two") return Crossover::TwoPoint;
    throw UsageError("--crossover must be one-point or two-point (got \"" + text + "\")");
}

std::string to_string(Crossover crossover) { return crossover == Crossover::OnePoint ? "one-point" : "two-point"; }

void validate(const GaOptions& o, int entries) {
    auto fail = [](const std::string& what) { throw UsageError(what); };
    if (o.population < 4 || o.population % 2 != 0)
        fail("--population must be even and >= 4 (got " + std::to_string(o.population) + ")");
    if (o.excluded < 0 || o.excluded > o.population - 2)
        fail("--excluded must be in [0, population - 2] = [0, " + std::to_string(o.population - 2) +
             "] so that two distinct parents remain (got " + std::to_string(o.excluded) + ")");
    if (o.generations < 1) fail("--generations must be >= 1 (got " + std::to_string(o.generations) + ")");
    if (!(o.p_c >= 0.0 && o.p_c <= 1.0)) fail("--p-c must be a probability in [0, 1] (got " + std::to_string(o.p_c) + ")");
    if (!(o.p_m >= 0.0 && o.p_m <= 1.0)) fail("--p-m must be a probability in [0, 1] (got " + std::to_string(o.p_m) + ")");
    if (!(o.random_share >= 0.0 && o.random_share <= 1.0))
        fail("--random-share must be in [0, 1] (got " + std::to_string(o.random_share) + ")");
    if (o.intervals < 1 || o.intervals > entries)
        fail("--intervals must be in [1, TF entries = " + std::to_string(entries) + "] (got " +
             std::to_string(o.intervals) + ")");
    if (o.elite < 0 || o.elite > o.population)
        fail("--elite must be in [0, population] (got " + std::to_string(o.elite) + ")");
    if (!(o.outside_low >= 0.0 && o.outside_low <= o.outside_high && std::isfinite(o.outside_high)))
        fail("the outside factor range must satisfy 0 <= low <= high < inf");
    if (entries < 2 && o.p_c > 0.0) fail("crossover needs a TF table of at least 2 entries");
}

double fitness(double distance) {
    if (!(distance < std::numeric_limits<double>::infinity())) return 0.0;
    return 1.0 / std::max(distance, 1e-300);
}

namespace {

struct Scored {
    std::vector<double> genes;
    std::vector<double> histogram;
    double distance = 0.0;
};

// Roulette wheel over weights (uniform when they sum to 0), skipping index `skip` (-1: none).
std::size_t roulette(SearchRng& rng, const std::vector<double>& weights, std::ptrdiff_t skip) {
    double total = 0.0;
    std::size_t candidates = 0;
    for (std::size_t i = 0; i < weights.size(); ++i)
        if (static_cast<std::ptrdiff_t>(i) != skip) {
            total += weights[i];
            ++candidates;
        }
    if (!(total > 0.0)) {
        std::uint64_t pick = rng.below(candidates);
        for (std::size_t i = 0; i < weights.size(); ++i)
            if (static_cast<std::ptrdiff_t>(i) != skip && pick-- == 0) return i;
    }
    const double target = rng.uniform() * total;
    double run = 0.0;
    std::size_t last = 0;
    for (std::size_t i = 0; i < weights.size(); ++i) {
        if (static_cast<std::ptrdiff_t>(i) == skip || weights[i] <= 0.0) continue;
        run += weights[i];
        last = i;
        if (target < run) return i;
    }
    return last;  // rounding at the top end
}

// The first generation: random tables, the start itself, then copies of the start with each of `intervals` equal
// parts scaled by one random factor (docs/search.md, "Initial population").
std::vector<std::vector<double>> initial_population(const TfTable& start, const Interval& interval,
                                                    double increase_asked, const GaOptions& options, SearchRng& rng) {
    const int n = start.entries, pop = options.population;
    const bool more = !(increase_asked < 1.0);  // NaN / undefined counts as "more"
    const double inside_high = std::max(2.0, std::min(16.0, 2.0 * (std::isfinite(increase_asked) ? increase_asked : 1.0)));
    const int random_members = static_cast<int>(std::floor(options.random_share * pop));
    std::vector<std::vector<double>> genomes;
    genomes.reserve(pop);
    for (int m = 0; m < pop; ++m) {
        std::vector<double> g(static_cast<std::size_t>(n));
        if (m < random_members) {
            for (double& v : g) v = rng.uniform();
        } else if (m == random_members && options.include_start) {
            g = start.alpha;  // the draw with every factor 1: the start itself
        } else {
            for (int part = 0; part < options.intervals; ++part) {
                // Entries [e0, e1) of the table: an equal share of N (the first N % intervals parts one longer).
                const int e0 = static_cast<int>(static_cast<long long>(part) * n / options.intervals);
                const int e1 = static_cast<int>(static_cast<long long>(part + 1) * n / options.intervals);
                const Interval range{static_cast<double>(e0) / n, static_cast<double>(e1) / n};
                const bool meets = range.x0 <= interval.x1 && (range.x1 > interval.x0 || e1 == n);
                const double factor = meets ? (more ? rng.uniform(1.0, inside_high) : rng.uniform(0.0, 1.0))
                                            : rng.uniform(options.outside_low, options.outside_high);
                for (int i = e0; i < e1; ++i)
                    g[static_cast<std::size_t>(i)] = std::clamp(start.alpha[static_cast<std::size_t>(i)] * factor, 0.0, 1.0);
            }
        }
        genomes.push_back(std::move(g));
    }
    return genomes;
}

// Histograms and distances to the goal of every genome (one call of `evaluate` for the whole generation).
std::vector<Scored> score_population(std::vector<std::vector<double>>& genes, int entries,
                                     const std::vector<double>& goal, const GaOptions& options,
                                     const EvaluateFn& evaluate, std::uint64_t& evaluations) {
    std::vector<TfTable> tables(genes.size());
    for (std::size_t i = 0; i < genes.size(); ++i) {
        tables[i].entries = entries;
        tables[i].alpha = genes[i];
    }
    std::vector<std::vector<double>> hists = evaluate(tables);
    if (hists.size() != genes.size()) throw Error("internal: evaluation returned the wrong number of histograms");
    evaluations += genes.size();
    std::vector<Scored> scored(genes.size());
    for (std::size_t i = 0; i < genes.size(); ++i) {
        scored[i].distance = distance(hists[i], goal, options.metric);
        scored[i].genes = std::move(genes[i]);
        scored[i].histogram = std::move(hists[i]);
    }
    return scored;
}

// Member indices fittest first; ties keep the population order (stable), so the order is fully determined.
std::vector<std::size_t> fittest_first(const std::vector<Scored>& current) {
    std::vector<std::size_t> order(current.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return fitness(current[a].distance) > fitness(current[b].distance); });
    return order;
}

GaGeneration generation_stats(const std::vector<Scored>& current, const std::vector<std::size_t>& order) {
    GaGeneration stats;
    stats.best = current[order.front()].distance;
    double sum = 0.0;
    int finite = 0;
    for (const Scored& s : current)
        if (std::isfinite(s.distance)) {
            sum += s.distance;
            ++finite;
        }
    stats.mean = finite ? sum / finite : std::numeric_limits<double>::infinity();
    return stats;
}

GaMember to_member(const Scored& s, int entries) {
    GaMember m;
    m.table.entries = entries;
    m.table.alpha = s.genes;
    m.histogram = s.histogram;
    m.distance = s.distance;
    return m;
}

// With probability p_c, swaps genes [cut, N) (one-point) or [c1, c2) (two-point) between the two parents' copies.
void cross_over(std::vector<double>& a, std::vector<double>& b, const GaOptions& options, SearchRng& rng) {
    if (!rng.chance(options.p_c)) return;
    const int n = static_cast<int>(a.size());
    if (options.crossover == Crossover::OnePoint) {
        const int cut = rng.between(1, n - 1);  // genes [cut, N) swap
        std::swap_ranges(a.begin() + cut, a.end(), b.begin() + cut);
    } else {
        int c1 = rng.between(1, n - 1), c2 = rng.between(1, n - 1);
        if (c1 > c2) std::swap(c1, c2);  // genes [c1, c2) swap; c1 == c2 swaps nothing
        std::swap_ranges(a.begin() + c1, a.begin() + c2, b.begin() + c1);
    }
}

// Each gene becomes a uniform random opacity with probability p_m.
void mutate(std::vector<double>& genes, double p_m, SearchRng& rng) {
    for (double& gene : genes)
        if (rng.chance(p_m)) gene = rng.uniform();
}

// The next generation: the elite unchanged, then children of roulette-selected pairs among the P - U fittest
// (roulette by fitness; normalising the weights would not change the draw), crossed over and mutated.
std::vector<std::vector<double>> next_generation(const std::vector<Scored>& current,
                                                 const std::vector<std::size_t>& order, const GaOptions& options,
                                                 SearchRng& rng) {
    const int pop = options.population;
    const std::size_t kept = static_cast<std::size_t>(pop - options.excluded);
    std::vector<double> weights(kept);
    for (std::size_t i = 0; i < kept; ++i) weights[i] = fitness(current[order[i]].distance);
    std::vector<std::vector<double>> children;
    children.reserve(pop);
    for (int e = 0; e < options.elite; ++e) children.push_back(current[order[static_cast<std::size_t>(e)]].genes);
    while (static_cast<int>(children.size()) < pop) {
        const std::size_t first = roulette(rng, weights, -1);
        const std::size_t second = roulette(rng, weights, static_cast<std::ptrdiff_t>(first));
        std::vector<double> a = current[order[first]].genes, b = current[order[second]].genes;
        cross_over(a, b, options, rng);
        for (std::vector<double>* child : {&a, &b}) {
            mutate(*child, options.p_m, rng);
            if (static_cast<int>(children.size()) < pop) children.push_back(std::move(*child));
        }
    }
    return children;
}

}  // namespace

GaResult run_genetic(const TfTable& start, const std::vector<double>& goal, const Interval& interval,
                     double increase_asked, const GaOptions& options, const EvaluateFn& evaluate) {
    validate(start, "start transfer function");
    if (start.rows != 1) throw UsageError("the genetic search starts from a one-row (1D) TF");
    validate(options, start.entries);
    validate(interval);
    const int n = start.entries;
    SearchRng rng(options.seed);
    GaResult result;
    std::vector<std::vector<double>> genomes = initial_population(start, interval, increase_asked, options, rng);
    std::vector<Scored> current = score_population(genomes, n, goal, options, evaluate, result.evaluations);
    for (int gen = 0;; ++gen) {
        const std::vector<std::size_t> order = fittest_first(current);
        result.generations.push_back(generation_stats(current, order));
        const Scored& fittest = current[order.front()];
        if (gen == 0 || fitness(fittest.distance) > fitness(result.best_ever.distance)) {
            result.best_ever = to_member(fittest, n);
            result.best_ever_generation = gen;
        }
        if (gen + 1 == options.generations) {
            result.result = to_member(fittest, n);
            break;
        }
        std::vector<std::vector<double>> children = next_generation(current, order, options, rng);
        current = score_population(children, n, goal, options, evaluate, result.evaluations);
    }
    return result;
}

}  // namespace vh

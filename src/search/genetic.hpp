// The genetic TF search (docs/semantics.md, TF search): genome = TF table, fitness 1/D, roulette selection, crossover, mutation.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "analysis/distance.hpp"
#include "search/goal.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

enum class Crossover { OnePoint, TwoPoint };
Crossover parse_crossover(const std::string& text);  // "one-point"/"1", "two-point"/"2"; throws UsageError
std::string to_string(Crossover crossover);

struct GaOptions {
    int population = 60;     // P (even: P/2 pairs give P children)
    int excluded = 15;       // U least fit left out of selection
    int generations = 20;    // populations evaluated, the initial one included
    double p_c = 0.7;        // crossover probability per pair
    double p_m = 0.01;       // mutation probability per gene
    Crossover crossover = Crossover::OnePoint;
    DistanceOptions metric;  // EMD by default
    std::uint64_t seed = 1;
    // Initial population: this share of fully random tables (rounded down), the rest scaled copies of the start.
    double random_share = 0.25;
    int intervals = 16;      // equal intervals of the table scaled by one factor each
    // Factor ranges of the scaled copies (docs/search.md): inside the goal interval [1, max(2, min(16, 2F))]
    // when the goal asks for more (F = asked increase), [0, 1] when it asks for less; elsewhere [0, 2].
    double outside_low = 0.0, outside_high = 2.0;
    // Members copied unchanged into the next generation. The definition names none; one keeps the best so far in every
    // generation, so the result (the last generation's fittest) is the best ever found (docs/search.md).
    int elite = 1;
    bool include_start = true;  // the first scaled copy is the start itself (all factors 1)
};
// Throws UsageError naming the option ("--population must be even and >= 4 (got 7)").
void validate(const GaOptions& options, int entries);

// Histograms M of each table, in order (usually HistogramEngine::compute_many).
using EvaluateFn = std::function<std::vector<std::vector<double>>(const std::vector<TfTable>&)>;

struct GaGeneration {
    double best = 0.0;  // smallest distance of the generation
    double mean = 0.0;  // mean of its finite distances (+inf when none is finite)
};

struct GaMember {
    TfTable table;
    std::vector<double> histogram;
    double distance = 0.0;
};

struct GaResult {
    GaMember result;     // fittest member of the last generation (the defined result)
    GaMember best_ever;  // fittest member seen in any generation
    int best_ever_generation = 0;
    std::vector<GaGeneration> generations;
    std::uint64_t evaluations = 0;
};

// Fitness 1/D (0 for D = +inf; D = 0 counts as D = 1e-300).
double fitness(double distance);

// `increase_asked`: the goal's interval mass over the start's (>1 more, <1 less); chooses the factor ranges.
// The start table must be one row (TfRows::Single).
GaResult run_genetic(const TfTable& start, const std::vector<double>& goal, const Interval& interval,
                     double increase_asked, const GaOptions& options, const EvaluateFn& evaluate);

}  // namespace vh

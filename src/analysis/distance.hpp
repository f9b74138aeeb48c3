// Distances between histograms (docs/semantics.md, Distances): EMD (partial matching, exact) and the bin-by-bin / cumulative metrics.
#pragma once
#include <span>
#include <string>

#include "analysis/transport_simplex.hpp"

namespace vh {

enum class Metric { Emd, L1, L2, Lp, Intersection, Quadratic, Match };

// Which EMD algorithm: Auto picks an exact fast path (CDF for equal mass, line partial matching otherwise);
// Simplex forces the general transportation simplex; Fast forces the fast path.
enum class EmdSolver { Auto, Simplex, Fast };

struct DistanceOptions {
    Metric metric = Metric::Emd;
    double p = 2.0;  // exponent of Metric::Lp (>= 1)
    EmdSolver solver = EmdSolver::Auto;
    EmdInit init = EmdInit::Vogel;  // initial basis of the simplex (fewer pivots on unequal masses: docs/distances.md)
};

// One row of the metric table (distance.cpp): the CLI name ("lp" is written "lp:P" when it takes P), a one-line
// summary for help and docs, and the function.
struct MetricInfo {
    Metric metric;
    const char* name;
    bool takes_p;
    const char* summary;
    double (*compute)(std::span<const double> a, std::span<const double> b, const DistanceOptions& options);
};
// Every metric, in the order help and docs list them.
std::span<const MetricInfo> metric_table();
const MetricInfo& metric_info(Metric metric);
// The names joined by `separator` ("emd, l1, l2, lp:P, ..."), for --help and messages.
std::string metric_choices(const std::string& separator);

// A name of metric_choices: sets metric (and p). Throws UsageError.
void parse_metric(const std::string& text, DistanceOptions& options);
std::string metric_name(const DistanceOptions& options);  // inverse of parse_metric
EmdSolver parse_emd_solver(const std::string& text);      // "auto", "simplex", "fast"
std::string to_string(EmdSolver solver);
EmdInit parse_emd_init(const std::string& text);  // "vogel", "northwest" (or "nw")
std::string to_string(EmdInit init);

// Throws UsageError("histogram A has a NaN in bin 3") for NaN, infinite or negative values.
void validate_histogram(std::span<const double> h, const std::string& name);

struct EmdResult {
    double distance = 0.0;  // sum f d / sum f, in bins; 0 when both are empty, +inf when exactly one is
    std::string method;     // "empty", "cdf", "line-partial" or "simplex"
    double flow = 0.0;      // sum f (in the caller's units)
    TransportStats stats;   // simplex counters (zero for the fast paths)
};

// EMD with ground distance |i - j| in bins (docs/semantics.md, Distances). a and b must have the same number of bins.
EmdResult emd_detailed(std::span<const double> a, std::span<const double> b, const DistanceOptions& options = {});
double emd(std::span<const double> a, std::span<const double> b, const DistanceOptions& options = {});

// The metric of options.metric. Intersection is 1 - sum min(a_i, b_i) / sum b_i: b (the second operand, the
// goal/model histogram) normalises; 0 when both are empty, 1 when only b is. Quadratic form uses
// a_ij = 1 - |i-j| / (B-1) (A = all ones when B = 1). Match is sum |A^_i - B^_i| of the cumulative sums.
double distance(std::span<const double> a, std::span<const double> b, const DistanceOptions& options = {});

}  // namespace vh

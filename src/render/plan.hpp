// The plan of a histogram request: which path computes it (engine, run cache, depth slabs), with which kernel and
// march, in which launches, each choice with its reason. Decided here for the CLI, the C++ API, Python and MPI
// alike; the histogram file records it as settings.plan.
#pragma once
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "core/volume.hpp"

namespace vh {

// Everything the choices depend on.
struct HistogramRequest {
    const Volume* volume = nullptr;  // the host volume (type, size)
    const ClRuntime* runtime = nullptr;  // the device (type, fp64, memory limits)
    HistogramSettings settings;      // with precision, march, slabs and run_cache
    std::size_t views = 1;
    std::size_t tfs = 1;  // TFs at each view (a search's population: the run cache evaluates them together)
    bool tf_per_view_or_slice = false;  // a TF table of several rows (the run cache holds one-row TFs)
    bool progress = false;          // the caller reports progress between blocks of views (the API's callback)
    bool split_slabs = false;       // the CLI's --split slabs: the slabs across MPI ranks, in two passes
    int ranks = 1;                  // MPI ranks (with split_slabs, at least one slab each)
};

struct PlanChoice {
    std::string choice, reason;
};

struct HistogramPlan {
    enum class Route { Engine, RunCache, Slabs, SlabSplit };
    Route route = Route::Engine;
    KernelConfig config;             // the engine's configuration: accumulation, march
    int slabs = 1;                   // depth slabs (Slabs, SlabSplit)
    std::size_t views_per_block = 0;  // views per engine call (0: all in one)

    PlanChoice path, kernel, march, accumulation, slab_choice, chunking;
    nlohmann::json to_json() const;
};

// The plan for `request`; throws UsageError for a request no path serves (slabs with the run cache, ...).
HistogramPlan plan_histogram(const HistogramRequest& request);

// The configuration a device type starts from with the request's accumulation and march (fp64 checked).
KernelConfig plan_kernel_config(const DeviceInfo& device, const HistogramSettings& settings);

// Whether the run cache can hold `settings` (the engine's compute_many and the plan ask it); `why` gets the reason
// when it cannot.
bool run_cache_fits(const DeviceInfo& device, const KernelConfig& config, const HistogramSettings& settings,
                    std::string* why = nullptr);

// With the counts of these views and sampling settings cached by an earlier TF: the sums-only march where at least
// config.sums_only_min_clear of the bricks are clear for this TF (else the counting march is faster).
PlanChoice sums_only_choice(const KernelConfig& config, double clear_brick_share);

}  // namespace vh

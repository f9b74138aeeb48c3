// The one place where a histogram request's path, kernel, march, accumulation, slabs and launches are chosen.
#include "render/plan.hpp"

#include <algorithm>
#include <cstdio>

#include "core/error.hpp"
#include "render/slab_visibility.hpp"

namespace vh {

namespace {

// Views per engine call where the caller reports progress between calls (each view's numbers do not depend on the
// others in its launch, so blocks give the same histograms as one launch).
constexpr std::size_t kViewsPerProgressBlock = 8;

std::string percent(double share) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.0f%%", 100.0 * share);
    return buf;
}

// The packet kernel or visibility.cl, and why: uses_packet_kernel decides, the reason names the first of its
// conditions that fails (tests/render/plan_test.cpp checks that the two agree).
PlanChoice march_kernel(const Volume& volume, const KernelConfig& config, const std::string& device_type) {
    if (uses_packet_kernel(volume, config))
        return {"packet", device_type + " device, double accumulation, full march: visibility_packet.cl marches "
                                        "packets of 16 rays in lockstep (same histograms bit for bit)"};
    if (!config.packet_kernel)
        return {"scalar", "visibility.cl: the " + device_type + " configuration marches one ray per work-item in " +
                              std::to_string(config.group_width) + "x" + std::to_string(config.group_height) +
                              " work-groups (packets are the CPU devices' march)"};
    if (config.adaptive_march) return {"scalar", "visibility.cl: the adaptive march is visibility.cl's"};
    if (!config.double_accumulation)
        return {"scalar", "visibility.cl: the packet kernel accumulates in double only"};
    return {"scalar", "visibility.cl: the volume does not fit the packet kernel's layout (one work-item per "
                      "group, at least 4 voxels, byte offsets below 2^31)"};
}

std::string slab_reason(const HistogramSettings& s, int slabs, int device_slabs) {
    if (s.slabs > 0) return "--slabs " + std::to_string(s.slabs);
    return "--slabs 0: " + (device_slabs > 1 ? std::to_string(device_slabs) + " slabs fit the device's memory"
                                             : std::string("the volume fits the device")) +
           (slabs > device_slabs ? ", at least one per rank" : "");
}

}  // namespace

KernelConfig plan_kernel_config(const DeviceInfo& device, const HistogramSettings& settings) {
    KernelConfig config = device_kernel_config(device.type);
    config.double_accumulation = settings.precision == Precision::Double && device.fp64;
    config.adaptive_march = settings.march == March::Adaptive;
    return config;
}

bool run_cache_fits(const DeviceInfo& device, const KernelConfig& config, const HistogramSettings& settings,
                    std::string* why) {
    const auto refuse = [&](const std::string& reason) {
        if (why) *why = reason;
        return false;
    };
    if (!device.fp64) return refuse("the device has no fp64");
    if (settings.ert > 0.0) return refuse("early ray termination: runs cannot stop part-way at T < ert");
    if (settings.tf_entries + settings.bins >= 65536) return refuse("TF entries + bins reach 65536 (16-bit class ids)");
    if (static_cast<std::uint64_t>(settings.bins) * config.population_lanes * sizeof(std::uint64_t) >
        device.local_memory / 2)
        return refuse("the bins of " + std::to_string(config.population_lanes) + " TFs exceed half the local memory");
    return true;
}

PlanChoice sums_only_choice(const KernelConfig& config, double clear_brick_share) {
    const std::string shares = percent(clear_brick_share) + " of the bricks clear for the TF (sums-only from " +
                               percent(config.sums_only_min_clear) + ")";
    if (clear_brick_share >= config.sums_only_min_clear)
        return {"sums-only", "the counts of these views were cached by an earlier TF, " + shares};
    return {"full", "the counts of these views were cached by an earlier TF, but only " + shares};
}

HistogramPlan plan_histogram(const HistogramRequest& r) {
    if (!r.volume || !r.runtime) throw UsageError("a histogram plan needs the volume and the device");
    const HistogramSettings& s = r.settings;
    const DeviceInfo& device = r.runtime->info();
    HistogramPlan plan;
    plan.config = plan_kernel_config(device, s);

    plan.accumulation = s.precision == Precision::Float ? PlanChoice{"float", "--precision float"}
                        : device.fp64 ? PlanChoice{"double", "--precision double (the default)"}
                                      : PlanChoice{"float", "--precision double, but the device has no fp64"};

    // Depth slabs: asked for, or as many as the device's memory needs.
    const int device_slabs = s.slabs > 0 ? s.slabs : slabs_for_device(*r.runtime, *r.volume);
    plan.slabs = r.split_slabs && s.slabs == 0 ? std::max(device_slabs, r.ranks) : device_slabs;
    plan.slab_choice = {std::to_string(plan.slabs), slab_reason(s, plan.slabs, device_slabs)};

    std::string run_cache_refusal;
    const bool run_cache = s.run_cache && s.precision == Precision::Double && !r.tf_per_view_or_slice &&
                           plan.slabs == 1 && !r.split_slabs &&
                           run_cache_fits(device, plan.config, s, &run_cache_refusal);
    const std::string march_asked = s.march == March::Adaptive
                                        ? "--march adaptive: brick by brick over the min/max brick grid, skipping the "
                                          "sampling and compositing that cannot change the histograms"
                                        : "--march full (the default): every sample";
    plan.march = {s.march == March::Adaptive ? "adaptive" : "full", march_asked};

    if (r.split_slabs || plan.slabs > 1) {
        const bool split = r.split_slabs;
        plan.route = split ? HistogramPlan::Route::SlabSplit : HistogramPlan::Route::Slabs;
        plan.path = split ? PlanChoice{"slab split", "--split slabs: each rank a block of the depth slabs for every "
                                                     "view, two passes joined by an exclusive scan of the slabs' depth "
                                                     "images"}
                          : PlanChoice{"slabs", "depth slabs uploaded in turn, the ray state carried from slab to "
                                                "slab (the single-volume histograms bit for bit)"};
        plan.kernel = {"slab", "slab_visibility.cl over each slab" +
                                   std::string(split ? " (pass 1: depth images, pass 2: histograms)" : "")};
        plan.chunking = split ? PlanChoice{"slabs x views", "one launch per slab and pass for every view"}
                              : PlanChoice{"slabs x view groups", "one launch per slab and group of views"};
        return plan;
    }
    if (run_cache) {
        plan.route = HistogramPlan::Route::RunCache;
        plan.path = {"run cache", "run_cache: each view's rays as runs of equal classification, built once per view, "
                                  "then every TF evaluated over the runs (equal to the full march to 1e-12 "
                                  "relative, counts exactly)"};
        const bool single = r.tfs == 1 && plan.config.single_tf_path;
        plan.kernel = single ? PlanChoice{"single TF", "one TF at a view: single_tf.cl walks the compacted runs"}
                             : PlanChoice{"population", "population.cl: " + std::to_string(plan.config.population_lanes) +
                                                            " TFs per SIMD vector over the runs"};
        plan.march = {"runs", "the runs replace the march once a view's cache is built"};
        plan.chunking = {"one view per launch", "the run cache holds one view"};
        return plan;
    }
    plan.route = HistogramPlan::Route::Engine;
    plan.path = {"engine", s.run_cache ? "run_cache asked, but " + (run_cache_refusal.empty()
                                                                        ? std::string("it needs double accumulation "
                                                                                      "and one-row TFs")
                                                                        : run_cache_refusal)
                                       : std::string("the whole volume on the device, every view in one launch "
                                                     "sequence")};
    plan.kernel = march_kernel(*r.volume, plan.config, kernel_config_kind(device.type));
    if (plan.kernel.choice == "packet" && plan.config.packet_gate_min_clear <= 1.0)
        plan.march.reason += "; the packet march skips the TF lookups of steps in bricks clear for the TF where at "
                             "least " + percent(plan.config.packet_gate_min_clear) + " of them are (its gate)";
    if (plan.config.count_cache)
        plan.march.reason += "; a later TF at the same views, counts cached, marches for the sums alone where at "
                             "least " + percent(plan.config.sums_only_min_clear) + " of the bricks are clear for it";
    plan.views_per_block = r.progress ? kViewsPerProgressBlock : 0;
    plan.chunking = {"launches of at most " + std::to_string(plan.config.chunk_samples) + " samples",
                     "whole views while a view is smaller, else rows of one view (progress and Ctrl-C between "
                     "launches)" + std::string(r.progress ? "; blocks of " + std::to_string(kViewsPerProgressBlock) +
                                                                " views between progress reports"
                                                          : "")};
    return plan;
}

nlohmann::json HistogramPlan::to_json() const {
    nlohmann::json out;
    for (const auto& [name, c] : {std::pair{"path", &path}, std::pair{"kernel", &kernel}, std::pair{"march", &march},
                                  std::pair{"accumulation", &accumulation}, std::pair{"slabs", &slab_choice},
                                  std::pair{"chunking", &chunking}})
        out[name] = {{"choice", c->choice}, {"reason", c->reason}};
    return out;
}

}  // namespace vh

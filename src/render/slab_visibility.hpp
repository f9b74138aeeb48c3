// Host side of kernels/slab_visibility.cl: visibility histograms of a volume cut into depth slabs along z, each slab
// uploaded in turn (out of core), so a volume larger than the device runs, or held by one MPI rank each
// (docs/scale-out.md).
#pragma once
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"
#include "core/histogram_types.hpp"
#include "core/progress.hpp"
#include "core/tf_table.hpp"
#include "core/volume.hpp"
#include "render/device_volume.hpp"

namespace vh {

// The voxel layers [bounds[s], bounds[s+1]) of slab s of `slabs` along z: bounds[s] = floor(s nz / slabs).
// Throws UsageError unless 1 <= slabs <= nz.
std::vector<std::int64_t> slab_bounds(std::int64_t nz, int slabs);

// The voxels of layers [z_begin, z_end) plus one ghost layer each side where the volume has one (trilinear samples
// of the slab's positions read the layer beyond); the first layer of the result is max(0, z_begin - 1).
Volume slab_volume(const Volume& volume, std::int64_t z_begin, std::int64_t z_end);

enum class SlabMode {
    // Each view's slabs in the order its rays cross them, the whole ray state (T, the open run, compensations,
    // flags) carried from slab to slab: the histograms equal the single-volume march bit for bit.
    Carry,
    // Two passes, as ranks holding one slab each do it (TwoPassSlabs): every slab's per-ray optical depth from
    // T = 1, their exclusive front-to-back sum, then every slab from its incoming T. Counts exact; sums within the
    // bound of docs/scale-out.md (runs end at slab boundaries and T_in is exp of a sum of rounded depths).
    TwoPass
};

struct SlabRun {
    std::vector<ViewHistogram> views;
    std::uint64_t uploads = 0;           // slab uploads
    std::uint64_t largest_slab_bytes = 0;
    std::uint64_t boundary_bytes = 0;    // per view and slab boundary: the incoming depth image (TwoPass)
    double kernel_ms = 0.0;
    // Over every view (TwoPass: of pass 2): the samples counted, those read from the volume (the adaptive march
    // counts the rest by brick, docs/semantics.md "Adaptive marching") and those composited.
    std::uint64_t samples = 0, samples_sampled = 0, samples_composited = 0;
};

// The histograms of engine.compute(tf, settings, views) on `volume`, computed over `slabs` slabs. `progress`, when
// given, is told after each slab launch (done and total launches: a slab per group of views, twice in TwoPass).
SlabRun compute_in_slabs(ClRuntime& runtime, const Volume& volume, KernelConfig config, const TfTable& tf,
                         const HistogramSettings& settings, const std::vector<View>& views, int slabs,
                         SlabMode mode = SlabMode::Carry, ProgressSink* progress = nullptr);

// The smallest slab count whose slab (and the launch's other buffers, estimated) fits the device's memory limits;
// 1 when the whole volume fits.
int slabs_for_device(const ClRuntime& runtime, const Volume& volume);

// --- Two passes, the pieces a rank holding some of the slabs runs (dist/slab_split.hpp puts them together) ---

// Per ray, the optical depth tau = -ln T through some slabs in fixed point (unit 2^-kDepthFractionBits), saturated
// at kDepthOpaque (T = 0: exp(-1024) is 0 in double). The image a slab boundary carries: a saturating sum of
// integers is exact, associative and commutative, so a slab's incoming image has the same bits however the slabs
// in front are grouped (one device, or blocks of slabs on any number of ranks, any MPI reduction order).
using DepthImage = std::vector<std::uint64_t>;
inline constexpr int kDepthFractionBits = 52;
inline constexpr std::uint64_t kDepthOpaque = std::uint64_t{1024} << kDepthFractionBits;
// min(a + b, kDepthOpaque) for a, b <= kDepthOpaque (no overflow: 2^63 < 2^64).
inline std::uint64_t depth_sum(std::uint64_t a, std::uint64_t b) {
    const std::uint64_t s = a + b;
    return s < kDepthOpaque ? s : kDepthOpaque;
}
// `into` += `from`, ray by ray (depth_sum).
void add_depths(DepthImage& into, const DepthImage& from);
// The depth of a ray that left a slab with transmittance T; `opacity` = 1 - T when the march tracked it more
// accurately (the float path while it is below 1/2), else negative.
std::uint64_t optical_depth(double transmittance, double opacity);
double depth_transmittance(std::uint64_t depth);  // exp(-tau), 0 at kDepthOpaque
double depth_opacity(std::uint64_t depth);        // -expm1(-tau), 1 at kDepthOpaque

// Slab s of `volume` (with its ghost layers) on the device, held while it is used. Not movable: the device volume
// refers to the slab's bytes.
class UploadedSlab {
public:
    UploadedSlab(ClRuntime& runtime, const Volume& volume, const std::vector<std::int64_t>& bounds, int s);
    UploadedSlab(const UploadedSlab&) = delete;
    UploadedSlab& operator=(const UploadedSlab&) = delete;
    int index() const { return index_; }
    const Volume& part() const { return part_; }
    const DeviceVolume& device() const { return device_; }

private:
    int index_;
    Volume part_;
    DeviceVolume device_;
};

// The two passes over `slabs` slabs of a volume for `views`: `volume` gives the dims, spacing, type and path (its
// voxels are not read; a rank may have dropped them after cutting its slabs), `range` the value range. The views are
// grouped by the direction they cross the slabs; each group's slabs are marched (pass 1, depth) and accumulated
// (pass 2) in any order and on any rank, and the integer totals of all slabs add up to the histograms.
class TwoPassSlabs {
public:
    TwoPassSlabs(ClRuntime& runtime, const Volume& volume, KernelConfig config, const TfTable& tf,
                 const HistogramSettings& settings, std::pair<double, double> range, const std::vector<View>& views,
                 int slabs);
    ~TwoPassSlabs();
    TwoPassSlabs(const TwoPassSlabs&) = delete;
    TwoPassSlabs& operator=(const TwoPassSlabs&) = delete;

    const std::vector<std::int64_t>& bounds() const { return bounds_; }
    int slabs() const { return static_cast<int>(bounds_.size()) - 1; }
    int groups() const;
    // Whether group g's rays cross the slabs from the last to the first (their z step is negative).
    bool descends(int g) const;
    std::size_t rays(int g) const;  // the group's views x rays per view: the length of its depth images
    std::size_t rays_per_view() const { return rays_per_view_; }
    // Pass 1: the depth of every ray of group g through `slab` alone, marched from T = 1.
    DepthImage depth(int g, const UploadedSlab& slab);
    // Pass 2: `slab`'s samples of group g's rays, marched from exp(-incoming), added to the totals.
    void accumulate(int g, const UploadedSlab& slab, const DepthImage& incoming);
    // The totals added so far, per view in view order: bins fixed-point sums, bins counts, VH_EXTRA_COUNT extras.
    std::vector<std::uint64_t> totals() const;
    // The histograms of totals summed over the slabs (on any rank).
    std::vector<ViewHistogram> histograms(const std::vector<std::uint64_t>& totals) const;
    double kernel_ms() const;

private:
    struct Group;
    std::vector<std::int64_t> bounds_;
    std::vector<View> views_;
    HistogramSettings settings_;
    KernelConfig config_{};  // the groups' launches refer to it
    double fixed_scale_ = 1.0;
    std::size_t rays_per_view_ = 0;
    bool double_ = true;
    std::vector<std::unique_ptr<Group>> groups_;
};

}  // namespace vh

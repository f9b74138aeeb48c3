// The one host-side struct holding every tuning knob of the kernels: the -D defines and the NDRanges come from it.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/histogram_types.hpp"
#include "core/volume.hpp"

namespace vh {

struct KernelConfig {
    // visibility.cl: work-items per work-group along the image's a and b axes, and rays per work-item (a tile). On
    // CPU devices one work-item per group marching a tile avoids local atomics; GPUs want many items of one ray
    // each. The result does not depend on any of these (integer accumulation).
    int group_width = 8;
    int group_height = 8;
    int tile_width = 1;
    int tile_height = 1;
    // Transmittance and visibility in double (when the device has cl_khr_fp64); float otherwise or when off.
    bool double_accumulation = true;
    // Nearest sampling of integer voxels classifies through a table of (entry, bin) per voxel value.
    bool class_table = true;
    // The most fraction bits of the 64-bit fixed-point accumulators; fewer are used when a view has many rays.
    int max_fixed_bits = 48;
    // run_cache.cl: a run_tile x run_tile tile of rays per work-item, one work-item per group.
    int run_tile = 8;
    // population.cl: TFs per SIMD vector (VH_LANES), vectors per launch (VH_MAX_CHUNKS), rays per work-item.
    int population_lanes = 8;
    int population_max_chunks = 16;
    int population_rays_per_item = 256;
    // volume_renderer.cl and slice_counts.cl: one ray per work-item, image_group x image_group work-groups.
    int image_group = 8;
    // visibility.cl: march brick by brick over the volume's min/max brick grid (VH_ADAPTIVE), skipping the sampling
    // and compositing that cannot change the result (docs/semantics.md, "Adaptive marching"); false marches every
    // sample (the full march). Same histograms bit for bit. Off by default: on this CPU a brick visit costs about
    // as much as the ~5 samples an 8^3 brick holds along a ray, so it does not pay yet (docs/performance.md).
    // Bricks of brick_size^3 cells (a power of two).
    bool adaptive_march = false;
    int brick_size = 8;
};

// Global and local sizes of one launch (dimensions 1..3; unused axes are 1).
struct LaunchRange {
    std::array<std::size_t, 3> global{1, 1, 1};
    std::array<std::size_t, 3> local{1, 1, 1};
    int dimensions = 1;
};

// Whether a launch with these settings classifies through the value table (VH_CLASS_LUT).
bool uses_class_table(VoxelType type, Interpolation interpolation, const KernelConfig& config);

// OpenCL C type name holding one voxel of `type`.
std::string opencl_voxel_type(VoxelType type);

// The sampling options alone (voxel type, interpolation, precision, index width) of vh_sampling.h. Only values that
// are fixed per volume and configuration go in, so PoCL's on-disk program cache stays warm across runs; 64-bit voxel
// indices are chosen for volumes of 2^31 voxels or more.
std::string sampling_build_options(const Volume& volume, Interpolation interpolation, bool double_precision);

// visibility.cl: options and the range of `views` views of a width x height ray grid (a work-item per tile, padded
// to whole work-groups).
std::string visibility_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);
LaunchRange visibility_range(const KernelConfig& config, int width, int height, std::size_t views);

// run_cache.cl (count_runs, write_runs): a run_tile x run_tile tile per work-item, in double.
std::string run_cache_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);
LaunchRange run_cache_range(const KernelConfig& config, int width, int height);

// population.cl (evaluate_population): lanes, chunks and rays per item; the range over `rays` rays.
std::string population_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);
LaunchRange population_range(const KernelConfig& config, std::uint64_t rays);
// gradient.cl (forward_sums, backward_keep): the rays per work-item of population.cl; its range is population_range.
std::string gradient_build_options(const KernelConfig& config);
// TFs evaluated by one population launch: at most lanes * max_chunks, as many whole vectors as `bins` x lanes
// fixed-point sums fit in `local_budget` bytes, at least one vector.
std::size_t population_per_launch(const KernelConfig& config, int bins, std::size_t local_budget);
// The population padded to whole vectors.
std::size_t population_padded(const KernelConfig& config, std::size_t count);

// volume_renderer.cl and slice_counts.cl: one ray per work-item in image_group^2 work-groups.
std::string render_build_options(const Volume& volume, Interpolation interpolation, bool double_precision);
std::string slice_counts_build_options(const Volume& volume, Interpolation interpolation, bool double_precision,
                                       bool local_counts);
LaunchRange image_range(const KernelConfig& config, int width, int height);

// The configuration suited to a device type ("CPU", "GPU", ... as DeviceInfo::type).
KernelConfig default_kernel_config(const std::string& device_type);

}  // namespace vh

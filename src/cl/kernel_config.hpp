// The one host-side struct holding every tuning knob of the kernels: the -D defines and the NDRanges come from it.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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
    // visibility_packet.cl: rays marched in lockstep as packets of 16 vector lanes (packet_width along a, 16 /
    // packet_width along b), a packet_tile_width x packet_tile_height tile of rays per work-item, one item per group.
    // Used where uses_packet_kernel says so (CPU devices, double accumulation); same histograms bitwise.
    bool packet_kernel = false;
    int packet_width = 16;
    int packet_tile_width = 16;
    int packet_tile_height = 4;
    // Hardware gathers where the compiler targets AVX-512; false: element-wise loads (the portable path, same values).
    bool packet_gather = true;
    // visibility_packet.cl's full march (a first TF, counts not cached) with the gate: a step where no lane can change
    // the sums (each is in a brick clear for the TF, kernel brick_class_codes, or its sums are final) skips the TF
    // lookups and the compositing; same histograms bit for bit. Used where at least this share of the bricks is
    // clear; above 1: never (the march without the brick grid). The CPU value is in default_kernel_config.
    double packet_gate_min_clear = 2.0;
    // The most fraction bits of the 64-bit fixed-point accumulators; fewer are used when a view has many rays.
    int max_fixed_bits = 48;
    // run_cache.cl: a run_tile x run_tile tile of rays per work-item, one work-item per group.
    int run_tile = 8;
    // population.cl: TFs per SIMD vector (VH_LANES), vectors per launch (VH_MAX_CHUNKS), rays per work-item.
    int population_lanes = 8;
    int population_max_chunks = 16;
    int population_rays_per_item = 256;
    // single_tf.cl: one TF at a view walks the compacted run cache instead of a population launch of VH_LANES lanes
    // (same sums bit for bit); off: the population launch serves one TF too.
    bool single_tf_path = true;
    // The previous launch sequence of single_tf.cl (its buffers made per call, a wait after each kernel), kept to be
    // measured against in bench/bench_single_tf.cpp; same kernels, same sums.
    bool single_tf_per_call_buffers = false;
    // volume_renderer.cl and slice_counts.cl: one ray per work-item, image_group x image_group work-groups.
    int image_group = 8;
    // Launches of visibility.cl and volume_renderer.cl are split into chunks of about this many samples (rays x
    // samples per ray): whole views while a view is smaller, else rows of one view. Progress is reported and an
    // interrupt lands between chunks; about 0.3 s of trilinear marching on a 2-core CPU, milliseconds on a GPU.
    std::uint64_t chunk_samples = std::uint64_t{1} << 25;
    // visibility.cl: march brick by brick over the volume's min/max brick grid (VH_ADAPTIVE), skipping the sampling
    // and compositing that cannot change the result (docs/semantics.md, "Adaptive marching"); false marches every
    // sample (the full march). Same histograms bit for bit. Off by default: on this CPU a brick visit costs about
    // as much as the ~5 samples an 8^3 brick holds along a ray, so it does not pay yet (docs/performance.md).
    // Bricks of brick_size^3 cells (a power of two).
    bool adaptive_march = false;
    int brick_size = 8;
    // HistogramEngine::compute keeps the TF-independent counts of each (views, sampling settings, bins) and, for a
    // later TF with the same ones, runs the adaptive march for the sums alone (render/count_cache.hpp); same
    // histograms bit for bit.
    bool count_cache = true;
    // ... where at least this share of the bricks is clear for the TF (no entry with opacity > 0 meets their
    // range); below it the counting march runs again, which is faster where few bricks are clear
    // (docs/performance.md "Adaptive marching"). 0: always. visibility.cl's sums-only march beat its full march
    // from 75 % clear (nearest; trilinear from 64 %); the CPU value, for the packet sums-only march, is in
    // default_kernel_config.
    double sums_only_min_clear = 0.75;
};

// Global and local sizes of one launch (dimensions 1..3; unused axes are 1), and the global offset of a chunk
// (get_global_id includes it, so a chunked kernel needs no change).
struct LaunchRange {
    std::array<std::size_t, 3> global{1, 1, 1};
    std::array<std::size_t, 3> local{1, 1, 1};
    std::array<std::size_t, 3> offset{0, 0, 0};
    int dimensions = 1;
};

// One chunk of a launch over views x rows of rays: views [first_view, first_view + views), ray rows
// [first_row, first_row + rows) of each.
struct LaunchChunk {
    std::size_t first_view = 0, views = 1;
    int first_row = 0, rows = 0;
};

// The chunks of a launch of `views` views of width x height rays of `samples` samples each, about
// config.chunk_samples samples each: whole views while one view is smaller than that, else row ranges of one view,
// starting on multiples of `row_granule` rows (the rows one row of work-groups covers). Every ray lies in exactly
// one chunk, in order.
std::vector<LaunchChunk> launch_chunks(const KernelConfig& config, int width, int height, int samples,
                                       std::size_t views, int row_granule);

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
// The rows one row of visibility work-groups covers (tile_height x group_height), and the range of one chunk.
int visibility_row_granule(const KernelConfig& config, bool packet = false);
LaunchRange visibility_chunk_range(const KernelConfig& config, int width, int height, const LaunchChunk& chunk,
                                   bool packet = false);

// Whether visibility_histogram launches visibility_packet.cl's packet kernel: when the configuration asks for it, with
// double accumulation, and the volume's byte offsets fit 32-bit lanes (at least 4 voxels).
bool uses_packet_kernel(const Volume& volume, const KernelConfig& config);
std::string visibility_packet_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);
LaunchRange visibility_packet_range(const KernelConfig& config, int width, int height, std::size_t views);

// run_cache.cl (count_runs, write_runs): a run_tile x run_tile tile per work-item, in double.
std::string run_cache_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);
LaunchRange run_cache_range(const KernelConfig& config, int width, int height);

// population.cl (evaluate_population): lanes, chunks and rays per item; the range over `rays` rays.
std::string population_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config);
LaunchRange population_range(const KernelConfig& config, std::uint64_t rays);
// gradient.cl (pair_tables, forward_sums, backward_keep): the rays per work-item and the lanes of population.cl
// (its range is population_range), and 32-bit pair ids where a cache has more than 65536 pairs.
std::string gradient_build_options(const KernelConfig& config, bool wide_pair_ids = false);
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
// A row chunk of image_range (launch_chunks with row_granule image_group, one view).
LaunchRange image_chunk_range(const KernelConfig& config, int width, int height, const LaunchChunk& chunk);

// The configuration suited to a device type ("CPU", "GPU", ... as DeviceInfo::type).
KernelConfig default_kernel_config(const std::string& device_type);

// The environment variable that forces a configuration whatever the device ("cpu" or "gpu"; unset or empty: the
// device's own), so the GPU configuration runs on PoCL's CPU device in the tests (docs/performance.md).
inline constexpr const char* kKernelConfigVariable = "VISHIST_KERNEL_CONFIG";
// The device type whose configuration runs: `device_type`, or the one VISHIST_KERNEL_CONFIG forces. Throws
// UsageError naming the variable for another value.
std::string kernel_config_kind(const std::string& device_type);
// default_kernel_config(kernel_config_kind(device_type)): what every engine, renderer and the CLI start from.
KernelConfig device_kernel_config(const std::string& device_type);

}  // namespace vh

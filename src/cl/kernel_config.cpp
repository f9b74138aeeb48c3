// Build options and launch ranges of every kernel from the host configuration.
#include "cl/kernel_config.hpp"

#include <algorithm>
#include <cstdlib>

#include "core/error.hpp"

namespace vh {

namespace {

std::size_t whole_groups(std::size_t items, std::size_t group) { return (items + group - 1) / group * group; }
std::size_t tiles(int rays, int tile) { return (static_cast<std::size_t>(rays) + tile - 1) / tile; }
std::string tile_options(int width, int height) {
    return " -DVH_TILE_W=" + std::to_string(width) + " -DVH_TILE_H=" + std::to_string(height);
}

}  // namespace

std::string opencl_voxel_type(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8: return "uchar";
        case VoxelType::UInt16: return "ushort";
        case VoxelType::Int16: return "short";
        case VoxelType::Float32: return "float";
    }
    return "uchar";
}

std::string sampling_build_options(const Volume& volume, Interpolation interpolation, bool double_precision) {
    const bool wide_index = volume.voxel_count() >= (std::int64_t{1} << 31);
    return "-cl-std=CL1.2 -cl-fp32-correctly-rounded-divide-sqrt -DVOXEL_T=" + opencl_voxel_type(volume.type) +
           " -DVH_NEAREST=" + (interpolation == Interpolation::Nearest ? "1" : "0") +
           " -DVH_DOUBLE=" + (double_precision ? "1" : "0") + " -DVH_INDEX_T=" + (wide_index ? "long" : "int");
}

bool uses_class_table(VoxelType type, Interpolation interpolation, const KernelConfig& config) {
    return config.class_table && interpolation == Interpolation::Nearest && type != VoxelType::Float32;
}

std::string visibility_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config) {
    const bool shared_local = config.group_width * config.group_height > 1;
    const bool table = uses_class_table(volume.type, interpolation, config);
    return sampling_build_options(volume, interpolation, config.double_accumulation) +
           " -DVH_CLASS_LUT=" + (table ? "1" : "0") +
           " -DVH_LUT_OFFSET=" + (volume.type == VoxelType::Int16 ? "32768" : "0") +
           tile_options(config.tile_width, config.tile_height) + " -DVH_SHARED_LOCAL=" + (shared_local ? "1" : "0") +
           " -DVH_ADAPTIVE=" + (config.adaptive_march ? "1" : "0") + " -DVH_BRICK=" + std::to_string(config.brick_size);
}

LaunchRange visibility_range(const KernelConfig& config, int width, int height, std::size_t views) {
    LaunchRange r;
    r.dimensions = 3;
    r.global = {whole_groups(tiles(width, config.tile_width), config.group_width),
                whole_groups(tiles(height, config.tile_height), config.group_height), views};
    r.local = {static_cast<std::size_t>(config.group_width), static_cast<std::size_t>(config.group_height), 1};
    return r;
}

int visibility_row_granule(const KernelConfig& config, bool packet) {
    return packet ? config.packet_tile_height : config.tile_height * config.group_height;
}

LaunchRange visibility_chunk_range(const KernelConfig& config, int width, int height, const LaunchChunk& chunk,
                                   bool packet) {
    // Rows past `height` in the last chunk's padding are skipped by the kernel (b < height), as in one launch.
    const int rows = std::min(chunk.rows, height - chunk.first_row);
    LaunchRange r = packet ? visibility_packet_range(config, width, rows, chunk.views)
                           : visibility_range(config, width, rows, chunk.views);
    const int rows_per_item = packet ? config.packet_tile_height : config.tile_height;
    r.offset = {0, static_cast<std::size_t>(chunk.first_row / rows_per_item), chunk.first_view};
    return r;
}

std::vector<LaunchChunk> launch_chunks(const KernelConfig& config, int width, int height, int samples,
                                       std::size_t views, int row_granule) {
    std::vector<LaunchChunk> out;
    if (views == 0 || width <= 0 || height <= 0) return out;
    const std::uint64_t target = std::max<std::uint64_t>(config.chunk_samples, 1);
    const std::uint64_t row_samples = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(std::max(samples, 1));
    const std::uint64_t view_samples = row_samples * static_cast<std::uint64_t>(height);
    if (view_samples <= target) {
        const std::size_t per_chunk = static_cast<std::size_t>(std::max<std::uint64_t>(target / view_samples, 1));
        for (std::size_t first = 0; first < views; first += per_chunk)
            out.push_back({first, std::min(per_chunk, views - first), 0, height});
        return out;
    }
    const int granule = std::max(row_granule, 1);
    const std::uint64_t granules = std::max<std::uint64_t>(target / (row_samples * granule), 1);
    const int rows = static_cast<int>(std::min<std::uint64_t>(granules * granule, static_cast<std::uint64_t>(height)));
    for (std::size_t v = 0; v < views; ++v)
        for (int first = 0; first < height; first += rows) out.push_back({v, 1, first, std::min(rows, height - first)});
    return out;
}

bool uses_packet_kernel(const Volume& volume, const KernelConfig& config) {
    const std::int64_t voxels = volume.voxel_count();
    const std::int64_t bytes = voxels * static_cast<std::int64_t>(voxel_size(volume.type));
    // One work-item per group is the CPU layout; larger groups mean visibility.cl's shared local histograms.
    const bool one_item_groups = config.group_width == 1 && config.group_height == 1;
    return config.packet_kernel && !config.adaptive_march && one_item_groups && config.double_accumulation && voxels >= 4 &&
           bytes < (std::int64_t{1} << 31);
}

std::string visibility_packet_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config) {
    const char* kind = "UCHAR";
    switch (volume.type) {
        case VoxelType::UInt8: kind = "UCHAR"; break;
        case VoxelType::UInt16: kind = "USHORT"; break;
        case VoxelType::Int16: kind = "SHORT"; break;
        case VoxelType::Float32: kind = "FLOAT"; break;
    }
    const bool table = uses_class_table(volume.type, interpolation, config);
    return sampling_build_options(volume, interpolation, true) + " -DVH_VOXEL_" + kind +
           " -DVH_CLASS_LUT=" + (table ? "1" : "0") +
           " -DVH_LUT_OFFSET=" + (volume.type == VoxelType::Int16 ? "32768" : "0") +
           " -DVH_PACKET_W=" + std::to_string(config.packet_width) +
           tile_options(config.packet_tile_width, config.packet_tile_height) +
           (config.packet_gather ? "" : " -DVH_NO_GATHER");
}

LaunchRange visibility_packet_range(const KernelConfig& config, int width, int height, std::size_t views) {
    LaunchRange r;
    r.dimensions = 3;
    r.global = {tiles(width, config.packet_tile_width), tiles(height, config.packet_tile_height), views};
    return r;
}

std::string run_cache_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config) {
    return sampling_build_options(volume, interpolation, true) + tile_options(config.run_tile, config.run_tile);
}

LaunchRange run_cache_range(const KernelConfig& config, int width, int height) {
    LaunchRange r;
    r.dimensions = 2;
    r.global = {tiles(width, config.run_tile), tiles(height, config.run_tile), 1};
    return r;
}

std::string population_build_options(const Volume& volume, Interpolation interpolation, const KernelConfig& config) {
    return sampling_build_options(volume, interpolation, true) +
           " -DVH_LANES=" + std::to_string(config.population_lanes) +
           " -DVH_MAX_CHUNKS=" + std::to_string(config.population_max_chunks) +
           " -DVH_RAYS_PER_ITEM=" + std::to_string(config.population_rays_per_item);
}

LaunchRange population_range(const KernelConfig& config, std::uint64_t rays) {
    LaunchRange r;
    r.global[0] = static_cast<std::size_t>((rays + config.population_rays_per_item - 1) / config.population_rays_per_item);
    return r;
}

std::string gradient_build_options(const KernelConfig& config, bool wide_pair_ids) {
    return "-cl-std=CL1.2 -DVH_RAYS_PER_ITEM=" + std::to_string(config.population_rays_per_item) +
           " -DVH_LANES=" + std::to_string(config.population_lanes) +
           (wide_pair_ids ? " -DVH_PAIR_ID=uint" : " -DVH_PAIR_ID=ushort");
}

std::size_t population_per_launch(const KernelConfig& config, int bins, std::size_t local_budget) {
    const std::size_t lanes = static_cast<std::size_t>(config.population_lanes);
    const std::size_t most = static_cast<std::size_t>(config.population_max_chunks) * lanes;
    const std::size_t fitting = local_budget / (static_cast<std::size_t>(bins) * sizeof(std::uint64_t)) / lanes * lanes;
    return std::max(std::min(most, fitting), lanes);
}

std::size_t population_padded(const KernelConfig& config, std::size_t count) {
    const std::size_t lanes = static_cast<std::size_t>(config.population_lanes);
    return (count + lanes - 1) / lanes * lanes;
}

std::string render_build_options(const Volume& volume, Interpolation interpolation, bool double_precision) {
    return sampling_build_options(volume, interpolation, double_precision) + tile_options(1, 1);
}

std::string slice_counts_build_options(const Volume& volume, Interpolation interpolation, bool double_precision,
                                       bool local_counts) {
    return sampling_build_options(volume, interpolation, double_precision) + tile_options(1, 1) +
           " -DVH_LOCAL_COUNTS=" + (local_counts ? "1" : "0");
}

LaunchRange image_range(const KernelConfig& config, int width, int height) {
    LaunchRange r;
    r.dimensions = 2;
    const std::size_t group = static_cast<std::size_t>(config.image_group);
    r.global = {whole_groups(static_cast<std::size_t>(width), group), whole_groups(static_cast<std::size_t>(height), group), 1};
    r.local = {group, group, 1};
    return r;
}

LaunchRange image_chunk_range(const KernelConfig& config, int width, int height, const LaunchChunk& chunk) {
    LaunchRange r = image_range(config, width, std::min(chunk.rows, height - chunk.first_row));
    r.offset = {0, static_cast<std::size_t>(chunk.first_row), 0};
    return r;
}

KernelConfig default_kernel_config(const std::string& device_type) {
    KernelConfig config;
    if (device_type == "CPU") {
        config.group_width = config.group_height = 1;
        config.tile_width = config.tile_height = 8;
        // visibility_packet.cl: 2.0-3.7x visibility.cl on trilinear, 0.8-1.6x on nearest (AMD EPYC, PoCL,
        // docs/performance.md); 4 x 4 packets beat 16 x 1 and 8 x 2 on nearest.
        config.packet_kernel = true;
        config.packet_width = 4;
        config.packet_tile_width = config.packet_tile_height = 8;
        // The packet sums-only march (visibility_packet_sums.cl) against the packet kernel's full march, one view
        // (bench_adaptive BM_SumsOnlyRule): 1.15-1.16x at 43 % of the bricks clear, 1.2-3.3x at 55-90 %, 0.64-0.91x
        // at 0 % (docs/performance.md, "Adaptive marching").
        config.sums_only_min_clear = 0.4;
        // The packet full march's gate (a first TF) against the march without it (bench_adaptive BM_AdaptiveVsFull,
        // bench_cref variants 6 and 7): 0.9-1.9x, median 1.3x, at 64-90 % of the bricks clear (CT volumes, bone TF),
        // 0.82-1.08x forced on where it never fires (cref.c's TF, no brick clear); shares between not measured
        // (docs/performance.md, "A first TF: the gate of the packet full march").
        config.packet_gate_min_clear = 0.6;
    }
    return config;
}

std::string kernel_config_kind(const std::string& device_type) {
    const char* forced = std::getenv(kKernelConfigVariable);
    if (forced == nullptr || *forced == '\0') return device_type;
    const std::string value = forced;
    if (value == "cpu") return "CPU";
    if (value == "gpu") return "GPU";
    throw UsageError(std::string(kKernelConfigVariable) + " is '" + value + "': expected cpu or gpu (or unset)");
}

KernelConfig device_kernel_config(const std::string& device_type) {
    return default_kernel_config(kernel_config_kind(device_type));
}

}  // namespace vh

// The visibility_histogram and sample_only launches of kernels/visibility.cl.
#include "render/visibility.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cl/device_memory.hpp"
#include "cl/kernel_launch.hpp"
#include "render/brick_class_codes.hpp"
#include "render/sample_rule.hpp"
#include "render/visibility_packet.hpp"
#include "render/visibility_packet_sums.hpp"

namespace vh {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

VisibilitySums run_visibility_histogram(const DeviceVolume& volume, const KernelConfig& config,
                                        Interpolation interpolation, const VisibilityInputs& in,
                                        ProgressSink* progress) {
    ClRuntime& runtime = volume.runtime();
    const std::size_t views = in.views.size(), bins = static_cast<std::size_t>(in.launch.bins);
    VisibilitySums out;
    const auto t_upload = Clock::now();
    const std::vector<float> pairs_float(in.tf_pairs.begin(), in.tf_pairs.end());
    const std::uint64_t histogram_bytes = views * bins * sizeof(cl_ulong);
    check_device_memory(runtime, "the histograms of " + std::to_string(views) + " views", histogram_bytes,
                        volume.volume().data.size() + in.tf_pairs.size() * sizeof(double) +
                            in.views.size() * sizeof(VhView) + in.class_table.size() * sizeof(std::uint16_t) +
                            2 * histogram_bytes + views * VH_EXTRA_COUNT * sizeof(cl_ulong));
    const cl::Buffer tf = config.double_accumulation ? input_buffer(runtime, in.tf_pairs, "tf pairs")
                                                     : input_buffer(runtime, pairs_float, "tf pairs");
    const cl::Buffer view_buffer = input_buffer(runtime, in.views, "views");
    const cl::Buffer class_buffer = input_buffer(runtime, in.class_table, "class table");
    const cl::Buffer sums = zeroed_buffer(runtime, views * bins * sizeof(cl_ulong), "visibility sums");
    const cl::Buffer counts = zeroed_buffer(runtime, views * bins * sizeof(cl_ulong), "sample counts");
    const cl::Buffer extras = zeroed_buffer(runtime, views * VH_EXTRA_COUNT * sizeof(cl_ulong), "ray extras");
    // The CPU packet variant (kernels/visibility_packet.cl) gives the same histograms bitwise as the full march;
    // uses_packet_kernel decides where it runs (never with the adaptive march).
    const bool adaptive = config.adaptive_march || in.sums_only;
    KernelConfig march_config = config;
    march_config.adaptive_march = adaptive;
    const bool packet = uses_packet_kernel(volume.volume(), march_config);
    // The packet full march may skip the TF lookups of steps in clear bricks (the gate, uses_packet_gate); no brick
    // can be clear where every TF entry has opacity > 0 (no class codes made then, no visibility.cl program built).
    const std::size_t prefix_row = static_cast<std::size_t>(in.launch.entries + 1);
    const std::size_t code_rows = in.alpha_prefix.size() / prefix_row;  // alpha_prefix_table's rows
    bool some_entry_clear = false;
    for (std::size_t r = 0; r < code_rows; ++r)
        some_entry_clear |= in.alpha_prefix[r * prefix_row + prefix_row - 1] < in.launch.entries;
    const bool gate_candidate = packet && config.packet_gate_min_clear <= 1.0 && some_entry_clear;
    // The brick grid is built once per volume (DeviceVolume owns it); the full march without the gate reads neither
    // table.
    const std::shared_ptr<const BrickGrid> grid =
        adaptive || gate_candidate ? volume.brick_grid(config.brick_size) : nullptr;
    out.upload_ms = ms_since(t_upload);

    // With the counts cached, the packet sums-only march (kernels/visibility_packet_sums.cl) where the counting
    // march is the packet kernel; the class codes still come from visibility.cl's brick_class_codes.
    const bool packet_sums = in.sums_only && uses_packet_sums_kernel(volume.volume(), config);
    // visibility.cl's program: the march where it is not the packet kernel, and the class codes (brick_class_codes)
    // for the adaptive march, the packet sums-only march and the gate (the options the adaptive march builds with).
    KernelConfig codes_config = march_config;
    codes_config.adaptive_march = true;
    const cl::Program scalar_program =
        !packet ? runtime.program("visibility.cl", visibility_build_options(volume.volume(), interpolation, march_config) +
                                                       (in.sums_only && !packet_sums ? " -DVH_SUMS_ONLY=1" : ""))
        : gate_candidate ? runtime.program("visibility.cl",
                                           visibility_build_options(volume.volume(), interpolation, codes_config))
                         : cl::Program();
    const auto t_kernel = Clock::now();
    const cl::Buffer codes = adaptive || gate_candidate
                                 ? brick_class_codes(runtime, scalar_program, *grid, class_buffer, in.launch,
                                                     in.alpha_prefix)
                                 : input_buffer(runtime, nullptr, 0, "brick class codes");
    const bool gate = gate_candidate &&
                      uses_packet_gate(config, packet_gate_needs_share(config)
                                                   ? clear_share(runtime, codes, grid->brick_total() * code_rows)
                                                   : 0.0);
    const cl::Program program = packet ? visibility_packet_program(volume, config, interpolation, gate) : scalar_program;
    const cl::Program march_program =
        packet_sums ? visibility_packet_sums_program(volume, config, interpolation) : program;
    // Held here: a kernel argument does not keep its buffer alive.
    const cl::Buffer reach =
        packet_sums ? brick_clear_reach(runtime, march_program, codes, *grid, code_rows) : cl::Buffer();
    KernelLaunch kernel(runtime, march_program,
                        packet        ? "visibility_histogram_packet"
                        : packet_sums ? "visibility_histogram_packet_sums"
                                      : "visibility_histogram");
    const LocalMemory local_sums{page_padded(bins * sizeof(cl_ulong))}, local_counts{page_padded(bins * sizeof(cl_uint))},
        local_extras{page_padded(VH_EXTRA_COUNT * sizeof(cl_ulong))};
    if (packet && !gate)  // the packet kernel marches every sample: no brick grid
        kernel.args(volume.buffer(), tf, class_buffer, view_buffer, in.launch, sums, counts, extras, local_sums,
                    local_counts, local_extras);
    else if (packet_sums)  // beside the codes, how far rays may skip through clear bricks
        kernel.args(volume.buffer(), tf, class_buffer, view_buffer, in.launch, sums, counts, extras, codes, reach,
                    local_sums, local_counts, local_extras);
    else
        kernel.args(volume.buffer(), tf, class_buffer, view_buffer, in.launch, sums, counts, extras, codes,
                    local_sums, local_counts, local_extras);
    // In chunks (KernelConfig::chunk_samples) so that progress is real and an interrupt lands between them; each
    // ray is marched by exactly one chunk and the sums are integer atomics, so the result is that of one launch.
    const int width = in.launch.width, height = in.launch.height;
    const std::uint64_t rays_per_view = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
    const std::uint64_t total_rays = rays_per_view * views;
    std::uint64_t done_rays = 0;
    if (progress) progress->advance(0, total_rays);
    for (const LaunchChunk& chunk :
         launch_chunks(config, width, height, in.launch.samples, views,
                       visibility_row_granule(config, packet || packet_sums))) {
        kernel.run(visibility_chunk_range(config, width, height, chunk, packet || packet_sums));
        ++out.launches;
        done_rays += static_cast<std::uint64_t>(chunk.rows) * static_cast<std::uint64_t>(width) * chunk.views;
        if (progress) progress->advance(done_rays, total_rays);
    }
    out.kernel_ms = ms_since(t_kernel);

    const auto t_read = Clock::now();
    out.sums = read_buffer<std::uint64_t>(runtime, sums, views * bins, "visibility sums");
    out.counts = read_buffer<std::uint64_t>(runtime, counts, views * bins, "sample counts");
    out.extras = read_buffer<std::uint64_t>(runtime, extras, views * VH_EXTRA_COUNT, "ray extras");
    out.readback_ms = ms_since(t_read);
    return out;
}

double clear_brick_share(const DeviceVolume& volume, const KernelConfig& config, Interpolation interpolation,
                         const VisibilityInputs& in) {
    ClRuntime& runtime = volume.runtime();
    KernelConfig adaptive = config;
    adaptive.adaptive_march = true;
    const std::shared_ptr<const BrickGrid> grid = volume.brick_grid(config.brick_size);
    const cl::Program program =
        runtime.program("visibility.cl", visibility_build_options(volume.volume(), interpolation, adaptive));
    const cl::Buffer class_buffer = input_buffer(runtime, in.class_table, "class table");
    const std::size_t rows = in.alpha_prefix.size() / static_cast<std::size_t>(in.launch.entries + 1);
    return clear_share(runtime, brick_class_codes(runtime, program, *grid, class_buffer, in.launch, in.alpha_prefix),
                       grid->brick_total() * rows);
}

double run_sample_only(const DeviceVolume& volume, const KernelConfig& config, Interpolation interpolation,
                       const VhView& view, const VhLaunch& launch) {
    ClRuntime& runtime = volume.runtime();
    const cl::Program program =
        runtime.program("visibility.cl", visibility_build_options(volume.volume(), interpolation, config));
    const LaunchRange range = visibility_range(config, launch.width, launch.height, 1);
    const cl::Buffer view_buffer = input_value(runtime, view, "view");
    const cl::Buffer out = output_buffer(runtime, sizeof(float) * range.global[0] * range.global[1], "sample sums");
    return KernelLaunch(runtime, program, "sample_only").args(volume.buffer(), view_buffer, launch, out).run(range);
}

std::vector<std::int32_t> alpha_prefix_table(const std::vector<double>& tf_pairs, int entries, int rows,
                                             bool per_slice, bool double_precision) {
    const int table_rows = per_slice ? 1 : rows;
    std::vector<std::int32_t> prefix(static_cast<std::size_t>(table_rows) * (entries + 1), 0);
    for (int r = 0; r < table_rows; ++r) {
        std::int32_t* row = prefix.data() + static_cast<std::size_t>(r) * (entries + 1);
        for (int e = 0; e < entries; ++e) {
            bool opaque_somewhere = false;  // per-slice tables: in any row
            for (int q = per_slice ? 0 : r; q < (per_slice ? rows : r + 1); ++q) {
                const double a = tf_pairs[2 * (static_cast<std::size_t>(q) * entries + e)];
                opaque_somewhere |= double_precision ? a != 0.0 : static_cast<float>(a) != 0.0f;
            }
            row[e + 1] = row[e] + (opaque_somewhere ? 1 : 0);
        }
    }
    return prefix;
}

std::vector<std::uint16_t> value_class_table(const Volume& volume, const HistogramSettings& settings,
                                             std::pair<double, double> range, const KernelConfig& config) {
    if (!uses_class_table(volume.type, settings.interpolation, config)) return {0, 0};  // unused placeholder
    // (entry, bin) of every voxel value by the arithmetic path's rule (render/sample_rule.hpp, docs/semantics.md
    // "Exact rounding"), which the CPU reference follows too; exact for integer v.
    const auto [lo, hi] = range;
    const int first = volume.type == VoxelType::Int16 ? -32768 : 0;
    const int count = volume.type == VoxelType::UInt8 ? 256 : 65536;
    std::vector<std::uint16_t> table(2 * static_cast<std::size_t>(count));
    const ValueClassifier classifier(lo, hi);
    auto cell = [&](double v, int cells) { return classifier.cell(v, cells); };
    for (int i = 0; i < count; ++i) {
        table[2 * i] = static_cast<std::uint16_t>(cell(first + i, settings.tf_entries));
        table[2 * i + 1] = static_cast<std::uint16_t>(cell(first + i, settings.bins));
    }
    return table;
}

}  // namespace vh

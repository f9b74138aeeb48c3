/* Visibility-histogram kernel (docs/semantics.md): one work-item marches one ray front to back; work-groups reduce into
   local fixed-point histograms and flush them into per-view global bins with integer atomics (order-independent). */
#include "vh_types.h"

#include "vh_rays.h"
#include "vh_sampling.h"
#ifndef VH_CLASS_LUT
#define VH_CLASS_LUT 0 /* 1: nearest sampling of integer voxels; (entry, bin) of every voxel value from a table */
#endif
#ifndef VH_LUT_OFFSET
#define VH_LUT_OFFSET 0 /* added to a voxel value to index the table (32768 for short) */
#endif
#ifndef VH_SHARED_LOCAL
#define VH_SHARED_LOCAL 1 /* 1: work-items of a group share the local histogram (atomics); 0: one item per group */
#endif

#if VH_SHARED_LOCAL
#define LOCAL_ADD_U64(p, x) atom_add((p), (x))
#define LOCAL_ADD_U32(p, x) atomic_add((p), (x))
#else
/* One work-item per group: the local histogram is private to it, so plain adds are exact and race-free. */
#define LOCAL_ADD_U64(p, x) (*(p) += (x))
#define LOCAL_ADD_U32(p, x) (*(p) += (x))
#endif

inline void flush_run(__local ulong* local_sum, __local uint* local_count, int bin, real sum, uint count,
                      real fixed_scale) {
    ulong fixed = (ulong)(sum * fixed_scale + (real)0.5);
    if (fixed) LOCAL_ADD_U64(&local_sum[bin], fixed);
    LOCAL_ADD_U32(&local_count[bin], count);
}

/* Marches one ray and adds its runs to the local histogram. */
inline void march_ray(__global const VOXEL_T* volume, __global const real2* tf, __global const ushort2* class_lut,
                      __global const VhView* v,
                      const VhLaunch* launch, int a, int b, __local ulong* local_sum, __local uint* local_count,
                      __local ulong* local_extra, real fixed_scale) {
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(v->step, v->step_lo);
    const real3 start = ray_start(v, a, b);
    int first = 0, last = -1;
    if (!clip_ray(start, step, upper, launch->samples, &first, &last)) return;
    const int bins = launch->bins, entries = launch->entries;
    const float bin_factor = (float)bins, entry_factor = (float)entries;
    const float span = launch->value_span, lo = launch->value_lo, ert = launch->ert;
    const float inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
    const int tf_row = launch->tf_row_kind == VH_TF_PER_VIEW ? min(v->view_index, launch->tf_rows - 1) : 0;
    __global const real2* tf_row_ptr = tf + (size_t)tf_row * entries;
    real transmittance = 1.0;
#if !VH_DOUBLE
    real opacity = 0.0; /* 1 - T tracked directly while small, where T itself would lose the tiny decrements */
    real opacity_carry = 0.0, run_carry = 0.0; /* Kahan compensation: long runs of tiny visibilities stay exact */
#endif
    bool live = true, terminated = false;
    int run_bin = -1;
    real run_sum = 0.0;
    uint run_count = 0;
    real3 position = start + ((real)first + (real)0.5) * step;
    for (int k = first; k <= last; ++k, position = start + ((real)k + (real)0.5) * step) {
#if VH_CLASS_LUT
        const ushort2 value_class = class_lut[(int)volume[nearest_index(position, dims)] + VH_LUT_OFFSET];
        const int entry = value_class.x, bin = value_class.y;
#else
        const float rel = sample_field(volume, position, dims) - lo;
        const int entry = classify(rel, entry_factor, span, inverse_span, entries - 1);
        /* floor(x N) >> log2(N/B) == floor(x B) exactly when N/B is a power of two */
        const int bin = launch->bin_shift >= 0 ? entry >> launch->bin_shift
                                               : classify(rel, bin_factor, span, inverse_span, bins - 1);
#endif
        if (bin != run_bin) {
            if (run_bin >= 0) flush_run(local_sum, local_count, run_bin, run_sum, run_count, fixed_scale);
            run_bin = bin;
            run_sum = 0.0;
            run_count = 0;
#if !VH_DOUBLE
            run_carry = 0.0f;
#endif
        }
        ++run_count;
        if (live) {
            if (transmittance < ert) {
                live = false;
                terminated = true;
                continue;
            }
            if (launch->tf_row_kind == VH_TF_PER_SLICE) tf_row_ptr = tf + (size_t)min(k, launch->tf_rows - 1) * entries;
            const real2 alpha = tf_row_ptr[entry];
            const real visibility = transmittance * alpha.x;
#if VH_DOUBLE
            run_sum += visibility;
#else
            {
                const real y = visibility - run_carry, t = run_sum + y;
                run_carry = (t - run_sum) - y;
                run_sum = t;
            }
#endif
#if VH_DOUBLE
            transmittance *= alpha.y;
#else
            if (opacity < 0.5f) {
                const real y = visibility - opacity_carry, t = opacity + y;
                opacity_carry = (t - opacity) - y;
                opacity = t;
                transmittance = 1.0f - opacity;
            } else {
                transmittance *= alpha.y;
            }
#endif
        }
    }
    if (run_bin >= 0) flush_run(local_sum, local_count, run_bin, run_sum, run_count, fixed_scale);
#if VH_DOUBLE
    const real ray_opacity_real = 1.0 - transmittance;
#else
    const real ray_opacity_real = opacity < 0.5f ? opacity : 1.0f - transmittance;
#endif
    const ulong ray_opacity = (ulong)(ray_opacity_real * fixed_scale + (real)0.5);
    if (ray_opacity) LOCAL_ADD_U64(&local_extra[VH_EXTRA_OPACITY], ray_opacity);
    if (terminated) LOCAL_ADD_U64(&local_extra[VH_EXTRA_TERMINATED], 1UL);
}

/* Global size (W', H', V) in work-items, each marching a VH_TILE_W x VH_TILE_H tile of rays (W', H' padded to the
   work-group size); local histograms hold `bins` entries. tf holds per entry (alpha corrected for the step,
   1 - corrected alpha), computed in double on the host and stored in the accumulation precision.
   out_sum / out_count: V x bins; out_extra: V x VH_EXTRA_COUNT. */
__kernel void visibility_histogram(__global const VOXEL_T* volume, __global const real2* tf,
                                   __global const ushort2* class_lut, __global const VhView* views, const VhLaunch launch,
                                   __global ulong* out_sum, __global ulong* out_count, __global ulong* out_extra,
                                   __local ulong* local_sum, __local uint* local_count, __local ulong* local_extra) {
    const int view = get_global_id(2);
    const int lid = get_local_id(0) + get_local_size(0) * get_local_id(1);
    const int lsize = get_local_size(0) * get_local_size(1);
    const int bins = launch.bins;
    for (int i = lid; i < bins; i += lsize) {
        local_sum[i] = 0;
        local_count[i] = 0;
    }
    for (int i = lid; i < VH_EXTRA_COUNT; i += lsize) local_extra[i] = 0;
    barrier(CLK_LOCAL_MEM_FENCE);

    const real fixed_scale = (real)launch.fixed_scale;
    __global const VhView* v = &views[view];
    FOR_EACH_RAY_OF_TILE(a, b, launch.width, launch.height)
        march_ray(volume, tf, class_lut, v, &launch, a, b, local_sum, local_count, local_extra, fixed_scale);
    barrier(CLK_LOCAL_MEM_FENCE);
    __global ulong* view_sum = out_sum + (size_t)view * bins;
    __global ulong* view_count = out_count + (size_t)view * bins;
    for (int i = lid; i < bins; i += lsize) {
        if (local_sum[i]) atom_add(&view_sum[i], local_sum[i]);
        if (local_count[i]) atom_add(&view_count[i], (ulong)local_count[i]);
    }
    for (int i = lid; i < VH_EXTRA_COUNT; i += lsize)
        if (local_extra[i]) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + i], local_extra[i]);
}

/* Ceiling for benchmarks: the same ray grid, clipping and sampling with no classification or histogram; each
   work-item writes the sum of its samples so the compiler cannot drop them. */
__kernel void sample_only(__global const VOXEL_T* volume, __global const VhView* views, const VhLaunch launch,
                          __global float* out) {
    const int3 dims = (int3)(launch.dims[0], launch.dims[1], launch.dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    __global const VhView* v = &views[get_global_id(2)];
    const real3 step = view_vector(v->step, v->step_lo);
    float total = 0.0f;
    FOR_EACH_RAY_OF_TILE(a, b, launch.width, launch.height) {
        const real3 start = ray_start(v, a, b);
        int first = 0, last = -1;
        if (!clip_ray(start, step, upper, launch.samples, &first, &last)) continue;
        for (int k = first; k <= last; ++k) total += sample_field(volume, start + ((real)k + (real)0.5) * step, dims);
    }
    out[get_global_id(0) + get_global_size(0) * (get_global_id(1) + get_global_size(1) * get_global_id(2))] = total;
}

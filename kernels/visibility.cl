/* Visibility-histogram kernel (SPEC §1-4): one work-item marches one ray front to back; work-groups reduce into
   local fixed-point histograms and flush them into per-view global bins with integer atomics (order-independent). */
#include "vh_types.h"

#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable

/* Tuning knobs: set by the host from one config struct (src/cl/kernel_config.hpp). */
#ifndef VOXEL_T
#define VOXEL_T uchar
#endif
#ifndef VH_NEAREST
#define VH_NEAREST 0
#endif
#ifndef VH_DOUBLE
#define VH_DOUBLE 1
#endif
#ifndef VH_INDEX_T
#define VH_INDEX_T int
#endif

#if VH_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double real;
typedef double2 real2;
typedef double3 real3;
#define convert_real3 convert_double3
#else
typedef float real;
typedef float2 real2;
typedef float3 real3;
#define convert_real3 convert_float3
#endif

inline float load_voxel(__global const VOXEL_T* volume, VH_INDEX_T index) { return (float)volume[index]; }

/* f at continuous voxel coordinate c (SPEC §1: trilinear between centres, clamp-to-edge; or nearest). */
inline float sample_field(__global const VOXEL_T* volume, real3 c, int3 dims) {
#if VH_NEAREST
    int3 i = clamp(convert_int3(floor(c + (real)0.5)), (int3)(0), dims - 1);
    return load_voxel(volume, i.x + (VH_INDEX_T)dims.x * (i.y + (VH_INDEX_T)dims.y * i.z));
#else
    real3 cc = clamp(c, (real3)(0), convert_real3(dims - 1));
    int3 i0 = min(convert_int3(cc), max(dims - 2, (int3)(0)));
    float3 w = convert_float3(cc - convert_real3(i0));
    int3 d1 = select((int3)(0), (int3)(1), dims > 1); /* stride to the +1 neighbour, 0 on a one-voxel axis */
    VH_INDEX_T sx = d1.x, sy = (VH_INDEX_T)d1.y * dims.x, sz = (VH_INDEX_T)d1.z * dims.x * dims.y;
    VH_INDEX_T base = i0.x + (VH_INDEX_T)dims.x * (i0.y + (VH_INDEX_T)dims.y * i0.z);
    float c000 = load_voxel(volume, base), c100 = load_voxel(volume, base + sx);
    float c010 = load_voxel(volume, base + sy), c110 = load_voxel(volume, base + sx + sy);
    float c001 = load_voxel(volume, base + sz), c101 = load_voxel(volume, base + sx + sz);
    float c011 = load_voxel(volume, base + sy + sz), c111 = load_voxel(volume, base + sx + sy + sz);
    float c00 = mad(w.x, c100 - c000, c000), c10 = mad(w.x, c110 - c010, c010);
    float c01 = mad(w.x, c101 - c001, c001), c11 = mad(w.x, c111 - c011, c011);
    float c0 = mad(w.y, c10 - c00, c00), c1 = mad(w.y, c11 - c01, c01);
    return mad(w.z, c1 - c0, c0);
#endif
}

/* hi + lo in double kernels, hi alone in float kernels. */
inline real3 view_vector(__global const float* hi, __global const float* lo) {
#if VH_DOUBLE
    return (real3)(hi[0], hi[1], hi[2]) + (real3)(lo[0], lo[1], lo[2]);
#else
    return (real3)(hi[0], hi[1], hi[2]);
#endif
}

inline bool inside_box(real3 c, real3 upper) {
    return all(c >= (real3)(-0.5)) && all(c <= upper);
}

/* The first and last sample index inside the box: one slab intersection, then a check of each end with the same
   arithmetic the loop uses, so the loop itself never tests the box. Returns false when the ray misses. */
inline bool clip_ray(real3 start, real3 step, real3 upper, int samples, int* first, int* last) {
    real s_lo = -INFINITY, s_hi = INFINITY;
    real st[3] = {step.x, step.y, step.z}, o[3] = {start.x, start.y, start.z}, up[3] = {upper.x, upper.y, upper.z};
    for (int a = 0; a < 3; ++a) {
        if (st[a] != 0) {
            real s1 = (-0.5 - o[a]) / st[a], s2 = (up[a] - o[a]) / st[a];
            s_lo = fmax(s_lo, fmin(s1, s2));
            s_hi = fmin(s_hi, fmax(s1, s2));
        } else if (o[a] < -0.5f || o[a] > up[a]) {
            return false;
        }
    }
    if (!(s_lo <= s_hi)) return false;
    int k0 = (int)clamp(ceil(s_lo - (real)0.5), (real)0, (real)samples);
    int k1 = (int)clamp(floor(s_hi - (real)0.5), (real)-1, (real)(samples - 1));
    while (k0 <= k1 && !inside_box(start + ((real)k0 + (real)0.5) * step, upper)) ++k0;
    while (k0 <= k1 && !inside_box(start + ((real)k1 + (real)0.5) * step, upper)) --k1;
    if (k0 > k1) return false;
    if (k0 > 0 && inside_box(start + ((real)(k0 - 1) + (real)0.5) * step, upper)) --k0;
    if (k1 < samples - 1 && inside_box(start + ((real)(k1 + 1) + (real)0.5) * step, upper)) ++k1;
    *first = k0;
    *last = k1;
    return true;
}

#ifndef VH_TILE_W
#define VH_TILE_W 1 /* rays per work-item along a */
#endif
#ifndef VH_TILE_H
#define VH_TILE_H 1 /* and along b */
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

/* floor(rel * factor / span) with the rounding of one correctly rounded division, without dividing: the quotient
   from the reciprocal is off by at most one, and the exact products decide. */
inline int classify(float rel, float factor, float span, float inverse_span, int top) {
    if (!(span > 0.0f)) return 0; /* hi == lo: every sample has x = 0 */
    const float scaled = rel * factor;
    int q = (int)floor(scaled * inverse_span);
    q += (float)(q + 1) * span <= scaled ? 1 : 0;
    q -= (float)q * span > scaled ? 1 : 0;
    return clamp(q, 0, top);
}

/* Marches one ray and adds its runs to the local histogram. */
inline void march_ray(__global const VOXEL_T* volume, __global const real2* tf, __global const VhView* v,
                      const VhLaunch* launch, int a, int b, __local ulong* local_sum, __local uint* local_count,
                      __local ulong* local_extra, real fixed_scale) {
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(v->step, v->step_lo);
    const real3 start = view_vector(v->origin, v->origin_lo) + (real)a * view_vector(v->axis_u, v->axis_u_lo) +
                        (real)b * view_vector(v->axis_v, v->axis_v_lo);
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
#endif
    bool live = true, terminated = false;
    int run_bin = -1;
    real run_sum = 0.0;
    uint run_count = 0;
    real3 position = start + ((real)first + (real)0.5) * step;
    for (int k = first; k <= last; ++k, position = start + ((real)k + (real)0.5) * step) {
        const float rel = sample_field(volume, position, dims) - lo;
        const int bin = classify(rel, bin_factor, span, inverse_span, bins - 1);
        if (bin != run_bin) {
            if (run_bin >= 0) flush_run(local_sum, local_count, run_bin, run_sum, run_count, fixed_scale);
            run_bin = bin;
            run_sum = 0.0;
            run_count = 0;
        }
        ++run_count;
        if (live) {
            if (transmittance < ert) {
                live = false;
                terminated = true;
                continue;
            }
            const int entry = classify(rel, entry_factor, span, inverse_span, entries - 1);
            if (launch->tf_row_kind == VH_TF_PER_SLICE) tf_row_ptr = tf + (size_t)min(k, launch->tf_rows - 1) * entries;
            const real2 alpha = tf_row_ptr[entry];
            const real visibility = transmittance * alpha.x;
            run_sum += visibility;
#if VH_DOUBLE
            transmittance *= alpha.y;
#else
            if (opacity < 0.5f) {
                opacity += visibility;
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
                                   __global const VhView* views, const VhLaunch launch,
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
    const int a0 = get_global_id(0) * VH_TILE_W, b0 = get_global_id(1) * VH_TILE_H;
    for (int tb = 0; tb < VH_TILE_H; ++tb)
        for (int ta = 0; ta < VH_TILE_W; ++ta) {
            const int a = a0 + ta, b = b0 + tb;
            if (a < launch.width && b < launch.height)
                march_ray(volume, tf, v, &launch, a, b, local_sum, local_count, local_extra, fixed_scale);
        }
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

/* Per-slice counts of in-interval samples for the depth heuristic (SPEC §7): one work-item per ray of one view;
   n_k = the number of samples at slice index k whose bin lies in [bin_lo, bin_hi]. Sampling, clipping and binning
   are the same arithmetic as visibility.cl (sample_field, view_vector, inside_box, clip_ray are copied from there;
   keep them in step), so sum_k n_k equals the visibility kernel's counts summed over those bins. */
#include "vh_types.h"

#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable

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
#ifndef VH_LOCAL_COUNTS
#define VH_LOCAL_COUNTS 1 /* 0: K slices do not fit in local memory; count straight into global memory */
#endif

#if VH_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double real;
typedef double3 real3;
#define convert_real3 convert_double3
#else
typedef float real;
typedef float3 real3;
#define convert_real3 convert_float3
#endif

/* --- copied from visibility.cl --- */
inline float load_voxel(__global const VOXEL_T* volume, VH_INDEX_T index) { return (float)volume[index]; }

inline float sample_field(__global const VOXEL_T* volume, real3 c, int3 dims) {
#if VH_NEAREST
    int3 i = clamp(convert_int3(floor(c + (real)0.5)), (int3)(0), dims - 1);
    return load_voxel(volume, i.x + (VH_INDEX_T)dims.x * (i.y + (VH_INDEX_T)dims.y * i.z));
#else
    real3 cc = clamp(c, (real3)(0), convert_real3(dims - 1));
    int3 i0 = min(convert_int3(cc), max(dims - 2, (int3)(0)));
    float3 w = convert_float3(cc - convert_real3(i0));
    int3 d1 = select((int3)(0), (int3)(1), dims > 1);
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
/* --- end of the copy --- */

/* Global size (W', H') padded to the work-group size; out_counts holds K ulongs (zeroed by the host);
   local_counts holds K uints when VH_LOCAL_COUNTS. */
__kernel void slice_counts(__global const VOXEL_T* volume, __global const VhView* views, const VhLaunch launch,
                           const int bin_lo, const int bin_hi, __global ulong* out_counts,
                           __local uint* local_counts) {
    const int a = get_global_id(0), b = get_global_id(1);
    const int samples = launch.samples;
#if VH_LOCAL_COUNTS
    const int lid = get_local_id(0) + get_local_size(0) * get_local_id(1);
    const int lsize = get_local_size(0) * get_local_size(1);
    for (int i = lid; i < samples; i += lsize) local_counts[i] = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
#endif
    int first = 0, last = -1;
    const int3 dims = (int3)(launch.dims[0], launch.dims[1], launch.dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    __global const VhView* v = &views[0];
    const real3 step = view_vector(v->step, v->step_lo);
    const real3 start = view_vector(v->origin, v->origin_lo) + (real)a * view_vector(v->axis_u, v->axis_u_lo) +
                        (real)b * view_vector(v->axis_v, v->axis_v_lo);
    if (a < launch.width && b < launch.height && clip_ray(start, step, upper, samples, &first, &last)) {
        const int bins = launch.bins;
        const float bin_factor = (float)bins, span = launch.value_span, lo = launch.value_lo;
        for (int k = first; k <= last; ++k) {
            const float f = sample_field(volume, start + ((real)k + (real)0.5) * step, dims);
            const int bin = span > 0.0f ? clamp((int)floor((f - lo) * bin_factor / span), 0, bins - 1) : 0;
            if (bin >= bin_lo && bin <= bin_hi) {
#if VH_LOCAL_COUNTS
                atomic_inc(&local_counts[k]);
#else
                atom_inc(&out_counts[k]);
#endif
            }
        }
    }
#if VH_LOCAL_COUNTS
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int i = lid; i < samples; i += lsize)
        if (local_counts[i]) atom_add(&out_counts[i], (ulong)local_counts[i]);
#endif
}

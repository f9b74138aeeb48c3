/* Sampling shared by the kernels (docs/semantics.md): voxel loads, trilinear/nearest fields, ray clipping, classification.
   Included by the .cl files; the host inlines it when building from the embedded sources. */
#ifndef VH_SAMPLING_H
#define VH_SAMPLING_H

/* The value-table build options of every march (kernel_config.cpp), with their defaults, once. */
#ifndef VH_CLASS_LUT
#define VH_CLASS_LUT 0 /* 1: nearest sampling of integer voxels; (entry, bin) of every voxel value from a table */
#endif
#ifndef VH_LUT_OFFSET
#define VH_LUT_OFFSET 0 /* added to a voxel value to index the table (32768 for short) */
#endif

#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable
/* Every a*b + c below is two roundings, never a fused multiply-add, on every device: sample positions and
   classification follow one documented rule (docs/semantics.md, "Exact rounding"; render/sample_rule.hpp), which
   the CPU reference follows too, so nearest-sampling counts agree exactly. mad() stays free to fuse. */
#pragma OPENCL FP_CONTRACT OFF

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

/* Index of the voxel nearest to continuous voxel coordinate c (ties go up). */
inline VH_INDEX_T nearest_index(real3 c, int3 dims) {
    /* c >= -0.5 inside the box, so truncation is floor */
    const int3 i = clamp(convert_int3(fmax(c + (real)0.5, (real3)(0))), (int3)(0), dims - 1);
    return i.x + (VH_INDEX_T)dims.x * (i.y + (VH_INDEX_T)dims.y * i.z);
}

/* f at continuous voxel coordinate c (docs/semantics.md, Sampling: trilinear between centres, clamp-to-edge; or nearest). */
inline float sample_field(__global const VOXEL_T* volume, real3 c, int3 dims) {
#if VH_NEAREST
    return load_voxel(volume, nearest_index(c, dims));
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

/* floor(rel * factor / span) with the rounding of one correctly rounded division (exact for integer data). Double
   kernels divide in double; float kernels multiply by the reciprocal, whose quotient is off by at most one, and let
   the exact products decide. */
inline int classify(float rel, float factor, float span, float inverse_span, int top) {
    if (!(span > 0.0f)) return 0; /* hi == lo: every sample has x = 0 */
#if VH_DOUBLE
    /* rel * factor is exact in double; one correctly rounded division gives the exact floor for integer data */
    const int q = (int)clamp((double)rel * (double)factor / (double)span, 0.0, (double)top);
    return q;
#else
    const float scaled = rel * factor;
    int q = (int)clamp(scaled * inverse_span, 0.0f, (float)top + 1.0f);
    q += (float)(q + 1) * span <= scaled ? 1 : 0;
    q -= (float)q * span > scaled ? 1 : 0;
    return clamp(q, 0, top);
#endif
}

#endif /* VH_SAMPLING_H */

/* Emission-absorption volume rendering (SPEC §1-3 sampling): one work-item composites one pixel's ray front to back,
   C = sum T_k a_k c_k + T_final * background, with optional Blinn-Phong headlight shading from central differences. */
#include "vh_types.h"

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

/* ---- Copied from visibility.cl (keep identical): field sampling, view vectors, box clipping. ---- */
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
/* ---- End of the copy. ---- */

/* grid = (width, height, samples K, entries N); dims.w unused; inv_spacing = 1/(sx, sy, sz);
   light = -d in world coordinates; shading = (ambient, diffuse, specular, shininess), used when shading_on.
   color: N x (r, g, b, unused); alpha: N x (corrected alpha, 1 - corrected alpha).
   out: height x width x RGB floats, row 0 at the top (+v up). */
__kernel void render_image(__global const VOXEL_T* volume, __global const float4* color, __global const real2* alpha,
                           __global const VhView* view, const int4 dims4, const float value_lo, const float value_span,
                           const int4 grid, const float4 background, const float4 inv_spacing, const float4 light,
                           const float4 shading, const int shading_on, __global float* out) {
    const int a = get_global_id(0), b = get_global_id(1);
    const int width = grid.x, height = grid.y, samples = grid.z, entries = grid.w;
    if (a >= width || b >= height) return;
    const int3 dims = dims4.xyz;
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(view->step, view->step_lo);
    const real3 start = view_vector(view->origin, view->origin_lo) + (real)a * view_vector(view->axis_u, view->axis_u_lo) +
                        (real)b * view_vector(view->axis_v, view->axis_v_lo);
    real transmittance = 1.0;
    real3 accumulated = (real3)(0);
    int first = 0, last = -1;
    if (clip_ray(start, step, upper, samples, &first, &last)) {
        const float entry_factor = (float)entries;
        for (int k = first; k <= last; ++k) {
            const real3 c = start + ((real)k + (real)0.5) * step;
            const float f = sample_field(volume, c, dims);
            const int entry = value_span > 0.0f ? clamp((int)floor((f - value_lo) * entry_factor / value_span), 0,
                                                        entries - 1)
                                                : 0;
            const real2 a_pair = alpha[entry];
            if (a_pair.x == 0) continue;
            real3 rgb = convert_real3(color[entry].xyz);
            if (shading_on) {
                const float gx = (sample_field(volume, c + (real3)(1, 0, 0), dims) -
                                  sample_field(volume, c - (real3)(1, 0, 0), dims)) * 0.5f * inv_spacing.x;
                const float gy = (sample_field(volume, c + (real3)(0, 1, 0), dims) -
                                  sample_field(volume, c - (real3)(0, 1, 0), dims)) * 0.5f * inv_spacing.y;
                const float gz = (sample_field(volume, c + (real3)(0, 0, 1), dims) -
                                  sample_field(volume, c - (real3)(0, 0, 1), dims)) * 0.5f * inv_spacing.z;
                const real3 g = (real3)(gx, gy, gz);
                const real len = length(g);
                if (len > 0) {
                    const real cosine = fabs(dot(g / len, convert_real3(light.xyz)));
                    const real diffuse = (real)shading.x + (real)shading.y * cosine;
                    const real specular = (real)shading.z * pow(cosine, (real)shading.w);
                    rgb = rgb * diffuse + specular;
                } else {
                    rgb = rgb * ((real)shading.x + (real)shading.y);
                }
            }
            accumulated += (transmittance * a_pair.x) * rgb;
            transmittance *= a_pair.y;
        }
    }
    accumulated += transmittance * convert_real3(background.xyz);
    const size_t pixel = ((size_t)(height - 1 - b) * width + a) * 3;
    out[pixel] = (float)accumulated.x;
    out[pixel + 1] = (float)accumulated.y;
    out[pixel + 2] = (float)accumulated.z;
}

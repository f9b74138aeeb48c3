/* TF-only re-evaluation at a fixed view: a per-view cache of each ray's runs of equal (TF entry, bin) class, built
   once by sampling, then many TFs (a GA population) evaluated over the runs in one launch, SIMD across the TFs. */
#include "vh_types.h"

#include "vh_sampling.h"

#ifndef VH_TILE_W
#define VH_TILE_W 8
#endif
#ifndef VH_TILE_H
#define VH_TILE_H 8
#endif
#ifndef VH_RAYS_PER_ITEM
#define VH_RAYS_PER_ITEM 256 /* consecutive rays one work-item evaluates */
#endif
#ifndef VH_LANES
#define VH_LANES 8 /* TFs per SIMD vector; the population is padded to a multiple */
#endif

/* Class of a sample: the cell of the merged partition of [0,1] by the N entries and the B bins. class_base[e] is the
   first class of entry e and bin_low[e] its first bin, so class = class_base[e] + bin - bin_low[e]. */
inline uint sample_class(float rel, const VhLaunch* launch, float inverse_span, __global const int* class_base,
                         __global const int* bin_low, __global const int* bin_high) {
    const int entry = classify(rel, (float)launch->entries, launch->value_span, inverse_span, launch->entries - 1);
    const int bin = clamp(classify(rel, (float)launch->bins, launch->value_span, inverse_span, launch->bins - 1),
                          bin_low[entry], bin_high[entry]);
    return (uint)(class_base[entry] + bin - bin_low[entry]);
}

/* Pass 1 (runs == 0): per ray, the number of runs into run_total[ray], and the TF-independent counts per bin.
   Pass 2: the runs themselves, class << 16 | length, from run_offset[ray]. One work-item per group, a tile of rays. */
__kernel void build_runs(__global const VOXEL_T* volume, __global const VhView* view, const VhLaunch launch,
                         __global const int* class_base, __global const int* bin_low, __global const int* bin_high,
                         __global const int* class_bin, __global uint* run_total, __global const ulong* run_offset,
                         __global uint* runs, __global ulong* out_count, __local uint* local_count) {
    const int bins = launch.bins;
    const bool write = runs != 0;
    if (!write)
        for (int i = 0; i < bins; ++i) local_count[i] = 0;
    const int3 dims = (int3)(launch.dims[0], launch.dims[1], launch.dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(view->step, view->step_lo);
    const float span = launch.value_span, lo = launch.value_lo;
    const float inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
    const int a0 = get_global_id(0) * VH_TILE_W, b0 = get_global_id(1) * VH_TILE_H;
    for (int tb = 0; tb < VH_TILE_H; ++tb)
        for (int ta = 0; ta < VH_TILE_W; ++ta) {
            const int a = a0 + ta, b = b0 + tb;
            if (a >= launch.width || b >= launch.height) continue;
            const int ray = b * launch.width + a;
            const real3 start = view_vector(view->origin, view->origin_lo) +
                                (real)a * view_vector(view->axis_u, view->axis_u_lo) +
                                (real)b * view_vector(view->axis_v, view->axis_v_lo);
            int first = 0, last = -1;
            uint count = 0;
            if (clip_ray(start, step, upper, launch.samples, &first, &last)) {
                __global uint* out = write ? runs + run_offset[ray] : 0;
                uint run_class = 0xffffffffu, run_length = 0;
                for (int k = first; k <= last; ++k) {
                    const float rel = sample_field(volume, start + ((real)k + (real)0.5) * step, dims) - lo;
                    const uint c = sample_class(rel, &launch, inverse_span, class_base, bin_low, bin_high);
                    if (c != run_class || run_length == 0xffffu) {
                        if (run_length) {
                            if (write) out[count] = run_class << 16 | run_length;
                            else local_count[class_bin[run_class]] += run_length;
                            ++count;
                        }
                        run_class = c;
                        run_length = 0;
                    }
                    ++run_length;
                }
                if (run_length) {
                    if (write) out[count] = run_class << 16 | run_length;
                    else local_count[class_bin[run_class]] += run_length;
                    ++count;
                }
            }
            if (!write) run_total[ray] = count;
        }
    if (!write)
        for (int i = 0; i < bins; ++i)
            if (local_count[i]) atom_add(&out_count[i], (ulong)local_count[i]);
}

#define LANE_VEC_(n) double##n
#define LANE_VEC(n) LANE_VEC_(n)
#define VLOAD_(n) vload##n
#define VLOAD(n) VLOAD_(n)
#define VSTORE_(n) vstore##n
#define VSTORE(n) VSTORE_(n)
#define CONVERT_ULONG_(n) convert_ulong##n
#define CONVERT_ULONG(n) CONVERT_ULONG_(n)
#define ULONG_VEC_(n) ulong##n
#define ULONG_VEC(n) ULONG_VEC_(n)
typedef LANE_VEC(VH_LANES) lanes_t;
typedef ULONG_VEC(VH_LANES) ulanes_t;

#ifndef VH_MAX_CHUNKS
#define VH_MAX_CHUNKS 16 /* population of at most VH_MAX_CHUNKS * VH_LANES TFs per launch */
#endif

/* Population evaluation. For class c and TF p (padded count `lanes_total`): alpha[c*P + p] = corrected opacity,
   keep[c*P + p] = 1 - alpha, log_keep[c*P + p] = log(1 - alpha) (-inf at alpha = 1). A run of n samples multiplies T
   by keep^n = exp(n log_keep) and shows T (1 - keep^n), exactly what n single samples give. Sums are fixed point
   per run and TF, so the result does not depend on how rays are split between work-items.
   out_sum: bins x P, out_opacity: P. */
/* Rays ray0 .. ray1-1 of one work-item (the body of both kernels below). */
inline void population_rays(__global const uint* runs, __global const ulong* run_offset, const int ray0, const int ray1,
                            __global const double* alpha, __global const double* keep, __global const double* log_keep,
                            __global const int* class_bin, const int lanes_total, const int bins,
                            const double fixed_scale, __global ulong* out_sum, __global ulong* out_opacity,
                            __local ulong* local_sum, __local ulong* local_opacity) {
    const int chunks = lanes_total / VH_LANES;
    for (int i = 0; i < bins * lanes_total; ++i) local_sum[i] = 0;
    for (int i = 0; i < lanes_total; ++i) local_opacity[i] = 0;
    lanes_t transmittance[VH_MAX_CHUNKS];
    for (int ray = ray0; ray < ray1; ++ray) {
        const ulong r0 = run_offset[ray], r1 = run_offset[ray + 1];
        if (r0 == r1) continue;
        for (int ch = 0; ch < chunks; ++ch) transmittance[ch] = (lanes_t)(1.0);
        for (ulong r = r0; r < r1; ++r) {
            const uint run = runs[r];
            const uint c = run >> 16, n = run & 0xffffu;
            const size_t row = (size_t)c * lanes_total;
            __local ulong* bin_sum = local_sum + (size_t)class_bin[c] * lanes_total;
            if (n == 1) {
                for (int ch = 0; ch < chunks; ++ch) {
                    const lanes_t a = VLOAD(VH_LANES)(ch, alpha + row);
                    const lanes_t t = transmittance[ch];
                    const lanes_t v = t * a;
                    transmittance[ch] = t * VLOAD(VH_LANES)(ch, keep + row);
                    const ulanes_t fixed = CONVERT_ULONG(VH_LANES)(v * fixed_scale + 0.5);
                    VSTORE(VH_LANES)(VLOAD(VH_LANES)(ch, bin_sum) + fixed, ch, bin_sum);
                }
            } else {
                for (int ch = 0; ch < chunks; ++ch) {
                    const lanes_t exponent = (double)n * VLOAD(VH_LANES)(ch, log_keep + row);
                    const lanes_t through = exp(exponent);
                    const lanes_t t = transmittance[ch];
                    const lanes_t v = -t * expm1(exponent); /* T (1 - keep^n) without cancellation at tiny alpha */
                    transmittance[ch] = t * through;
                    const ulanes_t fixed = CONVERT_ULONG(VH_LANES)(v * fixed_scale + 0.5);
                    VSTORE(VH_LANES)(VLOAD(VH_LANES)(ch, bin_sum) + fixed, ch, bin_sum);
                }
            }
        }
        for (int ch = 0; ch < chunks; ++ch) {
            const ulanes_t fixed = CONVERT_ULONG(VH_LANES)((1.0 - transmittance[ch]) * fixed_scale + 0.5);
            VSTORE(VH_LANES)(VLOAD(VH_LANES)(ch, local_opacity) + fixed, ch, local_opacity);
        }
    }
    if (ray0 >= ray1) return;
    for (int i = 0; i < bins * lanes_total; ++i)
        if (local_sum[i]) atom_add(&out_sum[i], local_sum[i]);
    for (int i = 0; i < lanes_total; ++i)
        if (local_opacity[i]) atom_add(&out_opacity[i], local_opacity[i]);
}

__kernel void evaluate_population(__global const uint* runs, __global const ulong* run_offset, const int rays,
                                  __global const double* alpha, __global const double* keep,
                                  __global const double* log_keep, __global const int* class_bin, const int lanes_total,
                                  const int bins, const double fixed_scale, __global ulong* out_sum,
                                  __global ulong* out_opacity, __local ulong* local_sum, __local ulong* local_opacity) {
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(rays, ray0 + VH_RAYS_PER_ITEM);
    population_rays(runs, run_offset, ray0, ray1, alpha, keep, log_keep, class_bin, lanes_total, bins, fixed_scale,
                    out_sum, out_opacity, local_sum, local_opacity);
}

/* The same over V views' run caches at once (a multi-view goal): the runs and offsets of the views concatenated,
   view v owning rays view_first_ray[v] .. view_first_ray[v+1]-1 and work-items view_first_item[v] ..
   view_first_item[v+1]-1 (so no work-item mixes views), with its own fixed-point scale. out_sum: V x bins x P,
   out_opacity: V x P. Per view the sums are those of evaluate_population on that view alone (fixed point). */
__kernel void evaluate_population_views(__global const uint* runs, __global const ulong* run_offset,
                                        __global const int* view_first_ray, __global const int* view_first_item,
                                        const int views, __global const double* view_fixed_scale,
                                        __global const double* alpha, __global const double* keep,
                                        __global const double* log_keep, __global const int* class_bin,
                                        const int lanes_total, const int bins, __global ulong* out_sum,
                                        __global ulong* out_opacity, __local ulong* local_sum,
                                        __local ulong* local_opacity) {
    const int item = get_global_id(0);
    int v = 0;
    while (v + 1 < views && item >= view_first_item[v + 1]) ++v;
    const int ray0 = view_first_ray[v] + (item - view_first_item[v]) * VH_RAYS_PER_ITEM;
    const int ray1 = min(view_first_ray[v + 1], ray0 + VH_RAYS_PER_ITEM);
    population_rays(runs, run_offset, ray0, ray1, alpha, keep, log_keep, class_bin, lanes_total, bins,
                    view_fixed_scale[v], out_sum + (size_t)v * bins * lanes_total, out_opacity + (size_t)v * lanes_total,
                    local_sum, local_opacity);
}

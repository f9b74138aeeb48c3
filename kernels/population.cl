/* TF-only re-evaluation at a fixed view: many TFs (a GA population) evaluated in one launch over the per-view run
   cache of run_cache.cl (each ray's runs of equal (TF entry, bin) class), SIMD across the TFs. */
#include "vh_types.h"

#include "vh_sampling.h"

#ifndef VH_RAYS_PER_ITEM
#define VH_RAYS_PER_ITEM 256 /* consecutive rays one work-item evaluates */
#endif
#ifndef VH_LANES
#define VH_LANES 8 /* TFs per SIMD vector; the population is padded to a multiple */
#endif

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
__kernel void evaluate_population(__global const uint* runs, __global const ulong* run_offset,
                                  __global const double* alpha, __global const double* keep,
                                  __global const double* log_keep, __global const int* class_bin,
                                  const VhPopulationLaunch launch, __global ulong* out_sum,
                                  __global ulong* out_opacity, __local ulong* local_sum, __local ulong* local_opacity) {
    const int rays = launch.rays, lanes_total = launch.lanes_total, bins = launch.bins;
    const double fixed_scale = (double)launch.fixed_scale;
    const int chunks = lanes_total / VH_LANES;
    for (int i = 0; i < bins * lanes_total; ++i) local_sum[i] = 0;
    for (int i = 0; i < lanes_total; ++i) local_opacity[i] = 0;
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(rays, ray0 + VH_RAYS_PER_ITEM);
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

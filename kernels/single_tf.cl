/* One TF at a fixed view, fast: the per-view run cache compacted to 16-bit pair ids (run_cache.cl's runs replaced by
   the index of their (class, length) pair, TF-independent), a per-TF table of each pair's transmittance factor and
   visibility factor, then one branchless walk per ray that stops once nothing more can reach the fixed-point sums.
   The arithmetic per run is population.cl's, so the sums equal evaluate_population's bit for bit. */
#include "vh_types.h"

#ifndef VH_RAYS_PER_ITEM
#define VH_RAYS_PER_ITEM 256 /* consecutive rays one work-item walks */
#endif
#ifndef VH_LANES
#define VH_LANES 8 /* the vector width of population.cl: exp and expm1 are evaluated at the same width */
#endif

#include "vh_pair_factors.h"

/* Per pair p (pair_key[p] = class << 16 | length n): factor[p] = (through, visible) with, as in population.cl,
   n = 1: through = keep[c], visible = alpha[c]; n > 1: through = exp(n log_keep[c]), visible = -expm1(n log_keep[c]).
   A run then does v = T * visible, T = T * through (T * (-e) is -T * e exactly). VH_LANES pairs per work-item. */
__kernel void single_tf_pairs(__global const uint* pair_key, const VhSingleTfLaunch launch,
                              __global const double* alpha, __global const double* keep,
                              __global const double* log_keep, __global double2* factor) {
    const int p0 = get_global_id(0) * VH_LANES;
    if (p0 >= launch.pairs) return;
    double2 f[VH_LANES];
    pair_factors(pair_key, launch.pairs, p0, alpha, keep, log_keep, f);
    for (int l = 0; l < VH_LANES && p0 + l < launch.pairs; ++l) factor[p0 + l] = f[l];
}

/* The walk: runs[r] is the pair id of run r, rays ray0 .. ray1-1 per work-item, sums fixed point per run as in
   population.cl. Once T * scale < 1/4 every later run adds 0 (its v <= T rounds to 0) and the ray's opacity term
   rounds to scale whatever T becomes, so the ray stops there with the same sums. out_sum: bins, then the
   opacity sum. */
__kernel void single_tf_walk(__global const ushort* runs, __global const ulong* run_offset,
                             __global const ushort* pair_bin, __global const double2* factor,
                             const VhSingleTfLaunch launch, __global ulong* out_sum, __local ulong* local_sum) {
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(launch.rays, ray0 + VH_RAYS_PER_ITEM);
    if (ray0 >= ray1) return;
    for (int i = 0; i < launch.bins; ++i) local_sum[i] = 0;
    const double scale = (double)launch.fixed_scale;
    const double stop = 0.25 / scale; /* exact: scale is a power of two */
    ulong opacity = 0;
    for (int ray = ray0; ray < ray1; ++ray) {
        const ulong r0 = run_offset[ray], r1 = run_offset[ray + 1];
        if (r0 == r1) continue;
        double t = 1.0;
        for (ulong r = r0; r < r1; ++r) {
            const uint p = runs[r];
            const double2 f = factor[p];
            const double v = t * f.y;
            t = t * f.x;
            local_sum[pair_bin[p]] += convert_ulong(v * scale + 0.5);
            if (t < stop) break;
        }
        opacity += convert_ulong((1.0 - t) * scale + 0.5);
    }
    for (int i = 0; i < launch.bins; ++i)
        if (local_sum[i]) atom_add(&out_sum[i], local_sum[i]);
    if (opacity) atom_add(&out_sum[launch.bins], opacity);
}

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

/* The walk (walk_fixed_point): runs[r] is the pair id of run r, VH_RAYS_PER_ITEM rays per work-item. */
__kernel void single_tf_walk(__global const pair_id_t* runs, __global const ulong* run_offset,
                             __global const ushort* pair_bin, __global const double2* factor,
                             const VhSingleTfLaunch launch, __global ulong* out_sum, __local ulong* local_sum) {
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(launch.rays, ray0 + VH_RAYS_PER_ITEM);
    if (ray0 >= ray1) return;
    walk_fixed_point(ray0, ray1, launch.bins, (double)launch.fixed_scale, runs, run_offset, pair_bin, factor, out_sum,
                     local_sum);
}

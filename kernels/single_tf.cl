/* One TF at a fixed view, fast: the per-view run cache compacted to 16-bit pair ids (run_cache.cl's runs replaced by
   the index of their (class, length) pair, TF-independent), a per-TF table of each pair's transmittance factor and
   visibility factor, then the walk: single_tf_groups walks the rays in groups of VH_GROUP_RAYS in lockstep
   (render/ray_groups.hpp), single_tf_walk one ray after the other (kept to be measured against). The arithmetic per
   run is population.cl's, so the sums equal evaluate_population's bit for bit. */
#include "vh_types.h"

#ifndef VH_RAYS_PER_ITEM
#define VH_RAYS_PER_ITEM 256 /* consecutive rays one work-item walks */
#endif
#ifndef VH_GROUP_RAYS
#define VH_GROUP_RAYS 4 /* rays of a group, walked in lockstep (set by the host, render/single_tf.cpp) */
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

/* The walk over ray groups: runs[group.x + i * VH_GROUP_RAYS + k] is run i of the group's ray k (group.y rows), the
   no-op pair (factor (1, 0): T unchanged, adds round(0) = 0) past the ray's end. Each ray of a group has its own T
   chain, the same float operations in the same order as walk_fixed_point's, so the groups' rays are independent
   chains the core overlaps, and its own copy of the local sums (bins each), so that their adds do not wait on each
   other; no branch per run. Every 8 rows the group stops once every ray's T scale < 1/4: from there every add is 0
   and each ray's opacity term rounds to scale (walk_fixed_point), so stopping there or at the end gives the same
   integer sums. The sums are integers, so the order of the adds does not change them. item_first: groups
   [item_first[w], item_first[w + 1]) of work-item w. local_sum: VH_GROUP_RAYS x bins. */
__kernel void single_tf_groups(__global const pair_id_t* runs, __global const uint2* groups,
                               __global const uint* item_first, __global const ushort* pair_bin,
                               __global const double2* factor, const VhSingleTfLaunch launch, __global ulong* out_sum,
                               __local ulong* local_sum) {
    const int item = get_global_id(0);
    const int bins = launch.bins;
    const double scale = (double)launch.fixed_scale;
    const double stop = 0.25 / scale; /* exact: scale is a power of two */
    for (int i = 0; i < VH_GROUP_RAYS * bins; ++i) local_sum[i] = 0;
    ulong opacity = 0;
    const uint g1 = item_first[item + 1];
    for (uint g = item_first[item]; g < g1; ++g) {
        const uint2 group = groups[g];
        __global const pair_id_t* row = runs + group.x;
        double t[VH_GROUP_RAYS];
        _Pragma("unroll") for (int k = 0; k < VH_GROUP_RAYS; ++k) t[k] = 1.0;
        for (uint i = 0; i < group.y; ++i, row += VH_GROUP_RAYS) {
            _Pragma("unroll") for (int k = 0; k < VH_GROUP_RAYS; ++k) {
                const pair_id_t p = row[k];
                const double2 f = factor[p];
                const double v = t[k] * f.y;
                t[k] = t[k] * f.x;
                local_sum[k * bins + pair_bin[p]] += convert_ulong(v * scale + 0.5);
            }
            if ((i & 7u) == 7u) {
                double most = t[0];
                _Pragma("unroll") for (int k = 1; k < VH_GROUP_RAYS; ++k) most = fmax(most, t[k]);
                if (most < stop) break;
            }
        }
        _Pragma("unroll") for (int k = 0; k < VH_GROUP_RAYS; ++k) opacity += convert_ulong((1.0 - t[k]) * scale + 0.5);
    }
    for (int i = 0; i < bins; ++i) {
        ulong sum = 0;
        for (int k = 0; k < VH_GROUP_RAYS; ++k) sum += local_sum[k * bins + i];
        if (sum) atom_add(&out_sum[i], sum);
    }
    if (opacity) atom_add(&out_sum[bins], opacity);
}

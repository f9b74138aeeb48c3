/* Reverse-mode gradient of a loss of the visibility histogram w.r.t. the per-class transmission factors, over the
   per-view run cache of population.cl (one TF, double precision), and the forward sums it needs.

   A ray's runs r = 1..R have class c_r (TF entry x bin), length n_r and K_r = k_c^n_r (k_c = 1 - corrected alpha).
   T_1 = 1, T_{r+1} = T_r K_r, V_r = T_r (1 - K_r); the loss sees the ray through sum_r g_{bin(r)} V_r with
   g_b = dL/dS_b. Every run's K_r scales the transmittance of everything behind it, so with the suffix
       B_R = 0,   B_{r-1} = g_r (1 - K_r) + K_r B_r      (= sum_{q > r-1} g_q V_q / T_r, no division)
   the derivative is dL/dK_r = T_r (B_r - g_r) and dL/dk_c = sum_{r: c_r = c} n_r k_c^(n_r - 1) T_r (B_r - g_r).

   The runs are walked as the ids of their distinct (class, length) pairs (the host compacts the cache once, as
   single_tf.cl's cache is compacted), so a run is one table lookup and no branch: per TF, pair_tables gives every
   pair its K (through), 1 - K (visible), dK/dk (slope) and, for a gradient, g of its bin.
   Per work-item sums are kept in local memory (fixed point for the value, double for the gradient) and added in a
   fixed order, so the result does not depend on scheduling. */
#include "vh_types.h"

#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable

/* VH_RAYS_PER_ITEM (consecutive rays one work-item handles, the split of population.cl), VH_LANES (its vector
   width: exp and expm1 are evaluated at the same width, so the sums equal population.cl's bit for bit) and
   VH_PAIR_ID (ushort, or uint for a cache of more than 65536 pairs) come from gradient_build_options. */
#ifndef VH_LANES
#define VH_LANES 8
#endif

#include "vh_pair_factors.h"

/* Per pair p (pair_key[p] = class << 16 | length n), VH_LANES pairs per work-item, as single_tf_pairs:
   factor[p] = (through, visible) = (keep[c], alpha[c]) for n = 1, (exp(n log_keep[c]), -expm1(n log_keep[c]))
   otherwise. With launch.with_step: step[p] = (through, visible g, dK/dk, g), g = bin_weight[bin of p] and
   dK/dk = n k^(n-1) = n K / k (1 for n = 1; 0 at k = 0 for n > 1). */
__kernel void pair_tables(const VhGradientLaunch launch, __global const uint* pair_key,
                          __global const double* alpha, __global const double* keep,
                          __global const double* log_keep, __global const ushort* pair_bin,
                          __global const double* bin_weight, __global double2* factor, __global double4* step) {
    const int p0 = get_global_id(0) * VH_LANES;
    if (p0 >= launch.pairs) return;
    double2 factors[VH_LANES];
    pair_factors(pair_key, launch.pairs, p0, alpha, keep, log_keep, factors);
    for (int l = 0; l < VH_LANES && p0 + l < launch.pairs; ++l) {
        const int p = p0 + l;
        const uint length = pair_key[p] & 0xffffu;
        const double k = keep[pair_key[p] >> 16];
        const double2 f = factors[l];
        if (!launch.with_step) {
            factor[p] = f;
        } else {
            const double slope = length == 1u ? 1.0 : (k > 0.0 ? (double)length * (f.x / k) : 0.0);
            const double g = bin_weight[pair_bin[p]];
            step[p] = (double4)(f.x, f.y * g, slope, g);
        }
    }
}

/* S_b of one TF: per run round(V_r 2^s) in 64-bit fixed point, as population.cl does for each lane, walked as
   single_tf_walk walks it: once T 2^s < 1/4 every later run adds 0 and the ray's opacity term rounds to 2^s, so the
   ray stops there with the same sums. out_sum: bins, then the opacity sum (over rays of 1 - T_final). Reads the
   run's pair id per run and writes nothing per run (the backward pass recomputes T_r itself: keeping T_r of every
   run for it, 8 bytes per run written and read back, measured slower in bench_gradient). */
__kernel void forward_sums(const VhGradientLaunch launch, __global const pair_id_t* runs,
                           __global const ulong* run_offset, __global const ushort* pair_bin,
                           __global const double2* factor, __global ulong* out_sum, __local ulong* local_sum) {
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(launch.rays, ray0 + VH_RAYS_PER_ITEM);
    if (ray0 >= ray1) return;
    walk_fixed_point(ray0, ray1, launch.bins, (double)launch.fixed_scale, runs, run_offset, pair_bin, factor, out_sum,
                     local_sum);
}

/* dL/dk_c per work-item: out_grad[item * classes + c], with step = pair_tables' (through, visible g, slope, g) and
   pair_class[p] = c. Two rays at a time (a, b; the last one alone when the item's count is odd), so that the two
   rays' dependency chains (T_{r+1} = T_r K_r forwards, B_{r-1} = g (1 - K) + K B_r backwards: a multiply and an add
   of latency each per run) overlap: a forward sweep writes both rays' T_r into this work-item's two slices of
   ray_scratch (launch.scratch_stride doubles each, at least the longest ray's runs; reused, so they stay in cache),
   then one backward pass over both, each ray from its last run, accumulates the derivative. A run is a table
   lookup, a multiply-add for B and one for the class's sum: no transcendental. */
__kernel void backward_keep(const VhGradientLaunch launch, __global const pair_id_t* runs,
                            __global const ulong* run_offset, __global const double4* step,
                            __global const ushort* pair_class, __global double* ray_scratch,
                            __global double* out_grad, __local double* local_grad) {
    const int rays = launch.rays, classes = launch.classes;
    for (int i = 0; i < classes; ++i) local_grad[i] = 0.0;
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(rays, ray0 + VH_RAYS_PER_ITEM);
    __global double* ta = ray_scratch + (size_t)get_global_id(0) * 2 * launch.scratch_stride;
    __global double* tb = ta + launch.scratch_stride;
    for (int ray = ray0; ray < ray1; ray += 2) {
        const ulong a0 = run_offset[ray], na = run_offset[ray + 1] - a0;
        const ulong b0 = ray + 1 < ray1 ? run_offset[ray + 1] : 0;
        const ulong nb = ray + 1 < ray1 ? run_offset[ray + 2] - b0 : 0;
        const ulong n = max(na, nb);
        double t_a = 1.0, t_b = 1.0;
        for (ulong i = 0; i < n; ++i) {
            if (i < na) {
                ta[i] = t_a;
                t_a *= step[runs[a0 + i]].x;
            }
            if (i < nb) {
                tb[i] = t_b;
                t_b *= step[runs[b0 + i]].x;
            }
        }
        double behind_a = 0.0, behind_b = 0.0; /* B_r: sum over the runs behind r of g V / T_{r+1} */
        for (ulong i = n; i > 0; --i) {
            if (i <= na) {
                const pair_id_t p = runs[a0 + i - 1];
                const double4 s = step[p];
                local_grad[pair_class[p]] += s.z * (ta[i - 1] * (behind_a - s.w));
                behind_a = s.y + s.x * behind_a;
            }
            if (i <= nb) {
                const pair_id_t p = runs[b0 + i - 1];
                const double4 s = step[p];
                local_grad[pair_class[p]] += s.z * (tb[i - 1] * (behind_b - s.w));
                behind_b = s.y + s.x * behind_b;
            }
        }
    }
    __global double* out = out_grad + (size_t)get_global_id(0) * classes;
    for (int i = 0; i < classes; ++i) out[i] = local_grad[i];
}

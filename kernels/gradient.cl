/* Reverse-mode gradient of a loss of the visibility histogram w.r.t. the per-class transmission factors, over the
   per-view run cache of population.cl (one TF, double precision), and the forward sums it needs.

   A ray's runs r = 1..R have class c_r (TF entry x bin), length n_r and K_r = k_c^n_r (k_c = 1 - corrected alpha).
   T_1 = 1, T_{r+1} = T_r K_r, V_r = T_r (1 - K_r); the loss sees the ray through sum_r g_{bin(r)} V_r with
   g_b = dL/dS_b. Every run's K_r scales the transmittance of everything behind it, so with the suffix
       B_R = 0,   B_{r-1} = g_r (1 - K_r) + K_r B_r      (= sum_{q > r-1} g_q V_q / T_r, no division)
   the derivative is dL/dK_r = T_r (B_r - g_r) and dL/dk_c = sum_{r: c_r = c} n_r k_c^(n_r - 1) T_r (B_r - g_r).
   The forward pass (which the loss needs anyway) stores T_r per run; one backward pass per ray then accumulates
   the derivative while it builds B_r.
   Per work-item sums are kept in double in local memory and written out per item; the host adds the items in a
   fixed order, so the result does not depend on scheduling. */
#include "vh_types.h"

#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable

/* VH_RAYS_PER_ITEM (consecutive rays one work-item handles, the split of population.cl) comes from KernelConfig
   (gradient_build_options). */

/* S_b of one TF: per run round(V_r 2^s) in 64-bit fixed point, as evaluate_population does for each lane.
   out_sum: bins, out_opacity: 1 (sum over rays of 1 - T_final). Reads 4 bytes per run and writes nothing per run
   (the backward pass recomputes T_r itself, so the value pass stores no T). */
__kernel void forward_sums(const VhGradientLaunch launch, __global const uint* runs, __global const ulong* run_offset,
                           __global const double* alpha, __global const double* keep,
                           __global const double* log_keep, __global const int* class_bin,
                           __global ulong* out_sum, __global ulong* out_opacity, __local ulong* local_sum) {
    const int rays = launch.rays, bins = launch.bins;
    const double fixed_scale = (double)launch.fixed_scale;
    for (int i = 0; i < bins; ++i) local_sum[i] = 0;
    ulong opacity = 0;
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(rays, ray0 + VH_RAYS_PER_ITEM);
    for (int ray = ray0; ray < ray1; ++ray) {
        const ulong r0 = run_offset[ray], r1 = run_offset[ray + 1];
        if (r0 == r1) continue;
        double t = 1.0;
        for (ulong r = r0; r < r1; ++r) {
            const uint run = runs[r];
            const uint c = run >> 16, n = run & 0xffffu;
            double v;
            if (n == 1) { /* most runs: no transcendental, as evaluate_population */
                v = t * alpha[c];
                t *= keep[c];
            } else {
                const double exponent = (double)n * log_keep[c];
                v = -t * expm1(exponent); /* T (1 - K) without cancellation at tiny alpha */
                t *= exp(exponent);
            }
            local_sum[class_bin[c]] += (ulong)(v * fixed_scale + 0.5);
        }
        opacity += (ulong)((1.0 - t) * fixed_scale + 0.5);
    }
    if (ray0 >= ray1) return;
    for (int i = 0; i < bins; ++i)
        if (local_sum[i]) atom_add(&out_sum[i], local_sum[i]);
    if (opacity) atom_add(out_opacity, opacity);
}

/* dL/dk_c per work-item: out_grad[item * classes + c]. alpha[c] = 1 - k_c (corrected opacity), keep[c] = k_c,
   log_keep[c] = log k_c (-inf at alpha = 1), bin_weight[b] = g_b. Per ray: a forward sweep writes T_r (the same
   arithmetic as forward_sums, so the same bits) into this work-item's slice of ray_scratch (launch.scratch_stride
   doubles, at least the longest ray's runs; reused ray after ray, so it stays in cache and costs no memory traffic),
   then one backward pass builds B_r and accumulates the derivative. The runs of the ray are read twice, the second
   time from cache. Runs of one sample (most of them) need no transcendental. */
__kernel void backward_keep(const VhGradientLaunch launch, __global const uint* runs, __global const ulong* run_offset,
                            __global const double* alpha, __global const double* keep, __global const double* log_keep,
                            __global const int* class_bin, __global const double* bin_weight,
                            __global double* ray_scratch, __global double* out_grad, __local double* local_grad) {
    const int rays = launch.rays, classes = launch.classes;
    for (int i = 0; i < classes; ++i) local_grad[i] = 0.0;
    const int ray0 = get_global_id(0) * VH_RAYS_PER_ITEM;
    const int ray1 = min(rays, ray0 + VH_RAYS_PER_ITEM);
    __global double* transmittance = ray_scratch + (size_t)get_global_id(0) * launch.scratch_stride;
    for (int ray = ray0; ray < ray1; ++ray) {
        const ulong r0 = run_offset[ray], r1 = run_offset[ray + 1];
        double t = 1.0;
        for (ulong r = r0; r < r1; ++r) { /* T_r, as forward_sums */
            const uint run = runs[r];
            const uint c = run >> 16, n = run & 0xffffu;
            transmittance[r - r0] = t;
            t *= n == 1 ? keep[c] : exp((double)n * log_keep[c]);
        }
        double behind = 0.0; /* B_r: sum over the runs behind r of g V / T_{r+1} */
        for (ulong r = r1; r > r0; --r) {
            const uint run = runs[r - 1];
            const uint c = run >> 16, n = run & 0xffffu;
            const double g = bin_weight[class_bin[c]], t = transmittance[r - 1 - r0];
            if (n == 1) {
                local_grad[c] += t * (behind - g);
                behind = alpha[c] * g + keep[c] * behind;
            } else {
                /* n k^(n-1) = n K / k; at k = 0 it is 0 for n > 1. */
                const double k = keep[c], exponent = (double)n * log_keep[c], through = exp(exponent);
                const double d_keep = k > 0.0 ? (double)n * (through / k) : 0.0;
                local_grad[c] += d_keep * t * (behind - g);
                behind = -expm1(exponent) * g + through * behind;
            }
        }
    }
    __global double* out = out_grad + (size_t)get_global_id(0) * classes;
    for (int i = 0; i < classes; ++i) out[i] = local_grad[i];
}

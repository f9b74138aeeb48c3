/* A compacted run cache (runs as ids of their (class, length) pairs) evaluated for one TF: the per-pair factors and
   the fixed-point walk, shared by single_tf.cl and gradient.cl so both use the same arithmetic (and both equal
   population.cl's sums bit for bit). Needs VH_LANES (the vector width of population.cl: exp and expm1 are evaluated
   at that width) defined first; VH_PAIR_ID is ushort, or uint for a cache of more than 65536 pairs. */
#ifndef VH_PAIR_FACTORS_H
#define VH_PAIR_FACTORS_H

#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#pragma OPENCL EXTENSION cl_khr_int64_base_atomics : enable

#ifndef VH_PAIR_ID
#define VH_PAIR_ID ushort
#endif
typedef VH_PAIR_ID pair_id_t;

#define LANE_VEC_(n) double##n
#define LANE_VEC(n) LANE_VEC_(n)
#define VLOAD_(n) vload##n
#define VLOAD(n) VLOAD_(n)
#define VSTORE_(n) vstore##n
#define VSTORE(n) VSTORE_(n)
typedef LANE_VEC(VH_LANES) lanes_t;

/* factor[l] = (through, visible) of pair p0 + l (pair_key = class << 16 | length n), l < VH_LANES, as population.cl
   has them: n = 1: (keep[c], alpha[c]); n > 1: (exp(n log_keep[c]), -expm1(n log_keep[c])). Lanes past the last
   pair repeat it (the caller stores only pairs < pairs). */
inline void pair_factors(__global const uint* pair_key, const int pairs, const int p0, __global const double* alpha,
                         __global const double* keep, __global const double* log_keep, double2* factor) {
    double n[VH_LANES], logs[VH_LANES];
    for (int l = 0; l < VH_LANES; ++l) {
        const uint key = pair_key[min(p0 + l, pairs - 1)];
        n[l] = (double)(key & 0xffffu);
        logs[l] = log_keep[key >> 16];
    }
    const lanes_t exponent = VLOAD(VH_LANES)(0, n) * VLOAD(VH_LANES)(0, logs);
    double through[VH_LANES], visible[VH_LANES];
    VSTORE(VH_LANES)(exp(exponent), 0, through);
    VSTORE(VH_LANES)(-expm1(exponent), 0, visible);
    for (int l = 0; l < VH_LANES; ++l) {
        const uint key = pair_key[min(p0 + l, pairs - 1)];
        const uint c = key >> 16;
        factor[l] = (key & 0xffffu) == 1u ? (double2)(keep[c], alpha[c]) : (double2)(through[l], visible[l]);
    }
}

/* S_b of one TF over rays ray0 .. ray1-1 (ray0 < ray1): per run v = T f.visible, T = T f.through, round(v scale) added
   in fixed point, as population.cl does per lane. Once T scale < 1/4 every later run adds 0 (its v <= T rounds to 0)
   and the ray's opacity term rounds to scale whatever T becomes, so the ray stops there with the same sums.
   out_sum: bins, then the opacity sum (over rays of 1 - T_final); local_sum: this work-item's bins. */
inline void walk_fixed_point(const int ray0, const int ray1, const int bins, const double scale,
                             __global const pair_id_t* runs, __global const ulong* run_offset,
                             __global const ushort* pair_bin, __global const double2* factor,
                             __global ulong* out_sum, __local ulong* local_sum) {
    for (int i = 0; i < bins; ++i) local_sum[i] = 0;
    const double stop = 0.25 / scale; /* exact: scale is a power of two */
    ulong opacity = 0;
    for (int ray = ray0; ray < ray1; ++ray) {
        const ulong r0 = run_offset[ray], r1 = run_offset[ray + 1];
        if (r0 == r1) continue;
        double t = 1.0;
        for (ulong r = r0; r < r1; ++r) {
            const pair_id_t p = runs[r];
            const double2 f = factor[p];
            const double v = t * f.y;
            t = t * f.x;
            local_sum[pair_bin[p]] += convert_ulong(v * scale + 0.5);
            if (t < stop) break;
        }
        opacity += convert_ulong((1.0 - t) * scale + 0.5);
    }
    for (int i = 0; i < bins; ++i)
        if (local_sum[i]) atom_add(&out_sum[i], local_sum[i]);
    if (opacity) atom_add(&out_sum[bins], opacity);
}

#endif

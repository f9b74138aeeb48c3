/* The per-TF factors of a compacted run cache's (class, length) pairs, shared by single_tf.cl and gradient.cl so the
   two evaluate them with the same arithmetic (and both equal population.cl's sums bit for bit).
   Needs VH_LANES (the vector width of population.cl: exp and expm1 are evaluated at that width) defined first. */
#ifndef VH_PAIR_FACTORS_H
#define VH_PAIR_FACTORS_H

#pragma OPENCL EXTENSION cl_khr_fp64 : enable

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

#endif

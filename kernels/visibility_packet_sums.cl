/* Sums-only visibility-histogram kernel for CPU devices, run when the counts are known (render/count_cache.hpp,
   docs/semantics.md "Counts cached, sums only"): one work-item marches packets of 16 parallel rays in lockstep in
   16-lane vector types, as kernels/visibility_packet.cl does, but composites only the samples that can change the
   sums. A step where every live lane is inside a clear brick (class codes of brick_class_codes, visibility.cl) and
   needs no sample to know where its run ends is not sampled, and the packet jumps to the first step where one of
   them may leave its brick; a lane stops at T == 0 (or T < ert), the packet when all its lanes have stopped. The
   samples that are taken use visibility_packet.cl's operations (vh_packet_lanes.h), so the sums, ray opacity and
   terminated rays are bitwise those of the full march (tests/render/count_cache_test.cpp). Double accumulation. */
#include "vh_types.h"

#include "vh_brick_codes.h"
#include "vh_rays.h"
#include "vh_sampling.h"

#if !VH_DOUBLE
#error "visibility_packet_sums.cl needs double accumulation (the host selects it only then)"
#endif
#ifndef VH_BRICK
#define VH_BRICK 8 /* cells per brick edge of the brick grid (kernels/brick_grid.cl) */
#endif

#ifndef VH_SUMS_HOPS
#define VH_SUMS_HOPS 4 /* bricks a lane looks ahead through clear bricks when no lane needs a sample */
#endif

#include "vh_packet_lanes.h"

/* Brick of each lane's sample position c along one axis: clamp(floor(c / VH_BRICK), 0, nb - 1), as visibility.cl's
   axis_brick (so a sample is in the brick the DDA of the adaptive march puts it in). */
inline lane_int lane_brick(lane_real c, int nb) {
    /* clamped to [0, nb - 1] first, where truncation is floor: the same integer for every c */
    return convert_int16(clamp(c * (1.0 / VH_BRICK), 0.0, (double)(nb - 1)));
}

/* Per lane, the first sample index whose position along one axis (o + (k + 0.5) * st, as the march computes it) lies
   beyond brick j of that axis in the ray's direction (INT_MAX: never, for the end bricks, which reach the box faces,
   or st == 0), or a step earlier where a position lies within 1e-6 of the brick face (the march's own arithmetic
   decides there: the caller re-reads the brick of the sample it lands on, so early is only slower). The estimate
   (truncated, from 1 / st) is that index or the one before, and one position test tells which. j may lie beyond
   the grid (a cube of bricks): never, as for the end bricks. */
inline lane_int brick_exit(lane_real o, double st, double inverse_st, lane_int j, int nb) {
    const double slack = 1e-6;
    if (st > 0.0) {
        const lane_real face = convert_double16((j + 1) * VH_BRICK);
        const lane_real estimate = clamp((face - o) * inverse_st - 0.5, 0.0, (double)INT_MAX / 2);
        lane_int k = convert_int16(estimate);
        k -= convert_int16(o + (convert_double16(k) + 0.5) * st < face - slack); /* -1 per true lane: k + 1 */
        return select((lane_int)(INT_MAX), k, j < nb - 1);
    }
    if (st < 0.0) {
        const lane_real face = convert_double16(j * VH_BRICK);
        const lane_real estimate = clamp((face - o) * inverse_st - 0.5, 0.0, (double)INT_MAX / 2);
        lane_int k = convert_int16(estimate);
        k -= convert_int16(o + (convert_double16(k) + 0.5) * st >= face + slack);
        return select((lane_int)(INT_MAX), k, j > 0);
    }
    return (lane_int)(INT_MAX);
}

inline int lanes_min(lane_int x) {
    const int8 a = min(x.lo, x.hi);
    const int4 b = min(a.lo, a.hi);
    const int2 c = min(b.lo, b.hi);
    return min(c.x, c.y);
}

/* Adds the sums of the runs of the lanes set in `lanes` to the work-item's histogram (flush_lanes of
   visibility_packet.cl without the counts, which the caller has). */
inline void flush_sums(__local ulong* local_sum, uint lanes, lane_int run_bin, lane_real run_sum, double fixed_scale) {
    int bins[16];
    double sums[16];
    vstore16(run_bin, 0, bins);
    vstore16(run_sum, 0, sums);
    while (lanes) {
        const int lane = __builtin_ctz(lanes);
        lanes &= lanes - 1;
        const ulong fixed = (ulong)(sums[lane] * fixed_scale + 0.5);
        if (fixed) local_sum[bins[lane]] += fixed;
    }
}

/* Makes the sums of the 16 rays of the packet whose lane 0 is ray (a0, b0) (lane l: a0 + l % VH_PACKET_W,
   b0 + l / VH_PACKET_W). Per lane and step, as the full march would, with three shortcuts that change no sum:
   - a sample with opacity 0 (every sample of a clear brick) changes neither T nor the run's sum, so it is taken only
     when the lane's run has a sum and the brick may hold another bin: there the sample says where the run ends;
     a clear brick of one bin ends (flushes) a run of another bin without a sample; a run whose sum is 0 is dropped
     (it adds nothing wherever it ends);
   - after T == 0, or T < ert (terminated when a sample follows, as the full march's test before the next sample), or
     with ert = 0 once T is too small to change a bit of the fixed-point sums or the ray opacity (below), no sample
     changes the histogram: the lane's run is flushed and the lane stops;
   - a step where no lane needs a sample is not sampled, and the packet jumps to the first step where a lane may
     leave its clear brick or starts. */
inline void march_packet_sums(__global const VOXEL_T* volume, __global const real2* tf,
                              __global const ushort2* class_lut, __global const VhView* v, const VhLaunch* launch,
                              int a0, int b0, __local ulong* local_sum, __local ulong* local_extra, double fixed_scale,
                              __global const int* brick_codes, __global const int* clear_reach) {
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(v->step, v->step_lo);
    double start_x[16], start_y[16], start_z[16];
    int first_k[16], last_k[16];
    int k_lo, k_hi;
    packet_rays(v, launch, a0, b0, step, upper, start_x, start_y, start_z, first_k, last_k, &k_lo, &k_hi);
    if (k_lo > k_hi) return;
    const lane_real sx0 = vload16(0, start_x), sy0 = vload16(0, start_y), sz0 = vload16(0, start_z);
    const lane_int first = vload16(0, first_k), last = vload16(0, last_k);

    const int bins = launch->bins, entries = launch->entries;
    const float bin_factor = (float)bins, entry_factor = (float)entries;
    const float span = launch->value_span, lo = launch->value_lo;
    const double ert = launch->ert;
    const int tf_row = launch->tf_row_kind == VH_TF_PER_VIEW ? min(v->view_index, launch->tf_rows - 1) : 0;
    __global const double* tf_row_ptr = (__global const double*)(tf + (size_t)tf_row * entries);
    const int count = dims.x * dims.y * dims.z;
    const int3 nb = brick_counts(dims);
    const real3 inverse_step = (real)1 / step; /* only for estimates (brick_exit) */
    __global const int* codes = brick_codes + (size_t)tf_row * ((size_t)nb.x * nb.y * nb.z); /* per-slice: union */
    __global const int* reach_of = clear_reach + (size_t)tf_row * ((size_t)nb.x * nb.y * nb.z);
#if !VH_NEAREST
    const int3 top_cell = max(dims - 2, (int3)(0));
    const int sx = dims.x > 1 ? 1 : 0, sy = dims.y > 1 ? dims.x : 0, sz = dims.z > 1 ? dims.x * dims.y : 0;
#endif
    const int ahead = prefetch_ahead(step, dims);
    /* Axis-z packets: visibility_packet.cl's caches of the slice (nearest) or the two z planes (trilinear); a cache
       is keyed by its z index, so steps skipped between two samples leave it right. */
    const bool along_z = step.x == 0.0 && step.y == 0.0 && all(sz0 == (lane_real)(sz0.s0));
    lane_int cell_xy = (lane_int)(0);
#if VH_NEAREST
    if (along_z) {
        const double kk = (double)k_lo + 0.5;
        const lane_real cx = sx0 + kk * step.x, cy = sy0 + kk * step.y;
        const lane_int ix = clamp(convert_int16(fmax(cx + 0.5, 0.0)), 0, dims.x - 1);
        const lane_int iy = clamp(convert_int16(fmax(cy + 0.5, 0.0)), 0, dims.y - 1);
        cell_xy = ix + dims.x * iy;
    }
    int slice_iz = INT_MIN;
#if VH_CLASS_LUT
    lane_int slice_class = (lane_int)(0);
#endif
#else
    lane_float wx_z = (lane_float)(0.0f), wy_z = (lane_float)(0.0f);
    if (along_z) {
        const double kk = (double)k_lo + 0.5;
        const lane_real cx = sx0 + kk * step.x, cy = sy0 + kk * step.y;
        const lane_real ccx = clamp(cx, 0.0, (double)(dims.x - 1)), ccy = clamp(cy, 0.0, (double)(dims.y - 1));
        const lane_int ix = min(convert_int16(ccx), top_cell.x), iy = min(convert_int16(ccy), top_cell.y);
        wx_z = convert_float16(ccx - convert_double16(ix));
        wy_z = convert_float16(ccy - convert_double16(iy));
        cell_xy = ix + dims.x * iy;
    }
    int plane_iz = INT_MIN;
    lane_float plane0 = (lane_float)(0.0f), plane1 = (lane_float)(0.0f);
#endif
    const double sz0_uniform = sz0.s0;

    ulong sampled = 0, composited = 0;
    lane_real transmittance = (lane_real)(1.0), run_sum = (lane_real)(0.0);
    lane_int run_bin = (lane_int)(-1);
    lane_int live = first <= last, terminated = (lane_int)(0);
    if (1.0 < ert) { /* the test before the first sample terminates every ray that has one */
        terminated = live;
        live = (lane_int)(0);
    }
    int k = k_lo;
    while (k <= k_hi && lane_bits(live & (k <= last))) {
        const lane_int going = live & (first <= k) & (k <= last);
        const double kk = (double)k + 0.5;
        const lane_real cx = sx0 + kk * step.x, cy = sy0 + kk * step.y, cz = sz0 + kk * step.z;
        const lane_int jx = lane_brick(cx, nb.x), jy = lane_brick(cy, nb.y), jz = lane_brick(cz, nb.z);
        const lane_int brick_index = jx + nb.x * (jy + nb.y * jz);
        const lane_int code = gather_words(codes, brick_index << 2);
        const lane_int clear = (code & VH_BRICK_CLEAR) != 0, one_bin = (code & VH_BRICK_BIN_MASK) - 1;
        /* Lanes in a clear brick: a run without a sum is dropped; a run of another bin than the brick's bin ends. */
        const lane_int open_in_clear = going & clear & (run_bin >= 0);
        const lane_int ends = open_in_clear & (one_bin >= 0) & (one_bin != run_bin) & convert_int16(run_sum != 0.0);
        if (lane_bits(ends)) flush_sums(local_sum, lane_bits(ends), run_bin, run_sum, fixed_scale);
        run_bin = select(run_bin, (lane_int)(-1), ends | (open_in_clear & convert_int16(run_sum == 0.0)));
        const lane_int need = going & (~clear | ((run_bin >= 0) & (one_bin < 0)));
        if (!lane_bits(need)) {
            /* Every live lane is in a clear brick whose samples tell it nothing. A lane with no run may go on while
               it stays inside the cube of clear bricks around its brick (clear_reach: every brick closer than r in
               the max norm is clear), a lane with a run to the end of its brick; from there it looks ahead again
               (up to VH_SUMS_HOPS times) while the brick it reaches lets it go on the same way. The packet goes on to
               the first step a lane reaches, or where a lane starts. Each reach is no later than the first sample
               outside the bricks it has checked, so no brick is passed unseen. */
            lane_int hx = jx, hy = jy, hz = jz, hop_index = brick_index;
            lane_int reach = (lane_int)(INT_MAX);
            lane_int onward = going;
            for (int hop = 0; hop < VH_SUMS_HOPS; ++hop) {
                const lane_int r =
                    select((lane_int)(1), max(gather_words(reach_of, hop_index << 2), (lane_int)(1)), run_bin < 0) - 1;
                const lane_int beyond =
                    min(min(brick_exit(sx0, step.x, inverse_step.x, step.x > 0.0 ? hx + r : hx - r, nb.x),
                            brick_exit(sy0, step.y, inverse_step.y, step.y > 0.0 ? hy + r : hy - r, nb.y)),
                        brick_exit(sz0, step.z, inverse_step.z, step.z > 0.0 ? hz + r : hz - r, nb.z));
                reach = select(reach, hop == 0 ? beyond : max(beyond, reach), onward);
                onward &= reach <= last;
                if (hop + 1 == VH_SUMS_HOPS || !lane_bits(onward)) break;
                const lane_real kr = convert_double16(select(last, reach, onward)) + 0.5;
                hx = lane_brick(sx0 + kr * step.x, nb.x);
                hy = lane_brick(sy0 + kr * step.y, nb.y);
                hz = lane_brick(sz0 + kr * step.z, nb.z);
                hop_index = hx + nb.x * (hy + nb.y * hz);
                const lane_int hop_code = gather_words(codes, hop_index << 2);
                const lane_int hop_bin = (hop_code & VH_BRICK_BIN_MASK) - 1;
                onward &= ((hop_code & VH_BRICK_CLEAR) != 0) & ((run_bin < 0) | (hop_bin == run_bin));
                if (!lane_bits(onward)) break;
            }
            const lane_int next = select(select((lane_int)(INT_MAX), first, live & (first > k)), reach, going);
            k = max(k + 1, min(lanes_min(next), k_hi + 1));
            continue;
        }
        sampled += popcount(lane_bits(need));
#if VH_NEAREST
        lane_int index;
        bool same_slice = false;
        if (along_z) {
            const int iz = clamp((int)fmax(sz0_uniform + kk * step.z + 0.5, 0.0), 0, dims.z - 1);
            same_slice = iz == slice_iz;
            slice_iz = iz;
            index = cell_xy + dims.x * dims.y * iz;
        } else {
            const lane_int ix = clamp(convert_int16(fmax(cx + 0.5, 0.0)), 0, dims.x - 1);
            const lane_int iy = clamp(convert_int16(fmax(cy + 0.5, 0.0)), 0, dims.y - 1);
            const lane_int iz = clamp(convert_int16(fmax(cz + 0.5, 0.0)), 0, dims.z - 1);
            index = ix + dims.x * (iy + dims.y * iz);
        }
#if VH_PREFETCH
        prefetch_rows(volume, index + ahead, dims.x, count);
#endif
#if VH_CLASS_LUT
        if (!same_slice)
            slice_class = gather_words(class_lut, (voxel_int(volume, index, count) + VH_LUT_OFFSET) << 2);
        const lane_int value_class = slice_class;
        const lane_int entry = value_class & 0xffff, bin = (value_class >> 16) & 0xffff;
#else
        lane_float f, unused;
        voxel_pair(volume, index, 0, count, &f, &unused);
#endif
#else
        lane_float f;
        if (along_z) {
            const double cz_uniform = sz0_uniform + kk * step.z;
            const double ccz = clamp(cz_uniform, 0.0, (double)(dims.z - 1));
            const int iz = min((int)ccz, top_cell.z);
            const float wz = (float)(ccz - (double)iz);
            if (iz != plane_iz) {
                const lane_int base = cell_xy + dims.x * dims.y * iz;
#if VH_PREFETCH
                prefetch_rows(volume, base + ahead, sy + sz, count);
#endif
                lane_float c000, c100, c010, c110, c001, c101, c011, c111;
                if (iz == plane_iz + 1 && sz != 0) {
                    plane0 = plane1;
                } else {
                    voxel_pair(volume, base, sx, count, &c000, &c100);
                    voxel_pair(volume, base + sy, sx, count, &c010, &c110);
                    const lane_float c00 = mad(wx_z, c100 - c000, c000), c10 = mad(wx_z, c110 - c010, c010);
                    plane0 = mad(wy_z, c10 - c00, c00);
                }
                voxel_pair(volume, base + sz, sx, count, &c001, &c101);
                voxel_pair(volume, base + sy + sz, sx, count, &c011, &c111);
                const lane_float c01 = mad(wx_z, c101 - c001, c001), c11 = mad(wx_z, c111 - c011, c011);
                plane1 = mad(wy_z, c11 - c01, c01);
                plane_iz = iz;
            }
            f = mad((lane_float)(wz), plane1 - plane0, plane0);
        } else {
            f = trilinear_lanes(volume, cx, cy, cz, dims, top_cell, sx, sy, sz, count, ahead);
        }
#endif
#if !VH_CLASS_LUT
        const lane_float rel = f - lo;
        const lane_int entry = classify_lanes(rel, entry_factor, span, entries - 1);
        const lane_int bin = launch->bin_shift >= 0 ? entry >> launch->bin_shift
                                                    : classify_lanes(rel, bin_factor, span, bins - 1);
#endif
        /* A sampled lane whose bin changes closes its run and starts a new one. */
        const lane_int change = need & (bin != run_bin);
        if (lane_bits(change)) {
            const uint flush = lane_bits(change & (run_bin >= 0));
            if (flush) flush_sums(local_sum, flush, run_bin, run_sum, fixed_scale);
            run_bin = select(run_bin, bin, change);
            run_sum = select(run_sum, (lane_real)(0.0), convert_long16(change));
        }
        if (launch->tf_row_kind == VH_TF_PER_SLICE)
            tf_row_ptr = (__global const double*)(tf + (size_t)min(k, launch->tf_rows - 1) * entries);
        const lane_int pair = entry << 1;
        const lane_real alpha = gather_doubles(tf_row_ptr, pair), keep = gather_doubles(tf_row_ptr, pair + 1);
        const long16 need_wide = convert_long16(need);
        composited += popcount(lane_bits(need & convert_int16((alpha > 0.0) & (transmittance > 0.0))));
        run_sum = select(run_sum, run_sum + transmittance * alpha, need_wide);
        transmittance = select(transmittance, transmittance * keep, need_wide);
        /* T < ert: nothing after changes the sums; terminated when a sample follows (the full march's test before
           it). With ert = 0, a T small enough changes no bit either. The visibilities still to come on the ray add
           up to at most T (T' * a = T' - T' (1 - a) telescopes, the table's a and 1 - a agreeing to an ulp: within
           2^-32 for rays of up to 2^19 samples), and every fixed-point rounding, fixed(x) = (ulong)(x *
           fixed_scale + 0.5), is monotone in x. So:
           - a later run sums to at most T (1 + 2^-20) (relative roundings of its additions): fixed 0 once
             T * fixed_scale < 1/4;
           - the open run ends between its sum s and s + 5 T (an addition s + x rounds to s while x < half an ulp of s,
             and to at most s + 3 x otherwise): if fixed gives one value at both ends, it gives it at the end;
           - the ray opacity: with T * fixed_scale < 1/4, (1 - T') * fixed_scale + 0.5 lies in (fixed_scale,
             fixed_scale + 1) for every T' <= T, so fixed(1 - T') is fixed_scale whatever T' the ray ends with.
           T == 0 is one such case. */
        const lane_int below = convert_int16(transmittance < ert);
        lane_int negligible = (lane_int)(0);
        if (ert <= 0.0) {
            const lane_real run_end = run_sum + 5.0 * transmittance;
            negligible = convert_int16(transmittance * fixed_scale < 0.25) &
                         convert_int16(convert_ulong16(run_sum * fixed_scale + 0.5) ==
                                       convert_ulong16(run_end * fixed_scale + 0.5));
        }
        const lane_int stop = need & (below | negligible | convert_int16(transmittance == 0.0));
        if (lane_bits(stop)) {
            terminated |= stop & below & (k < last);
            live &= ~stop;
            const uint flush = lane_bits(stop & (run_bin >= 0));
            if (flush) flush_sums(local_sum, flush, run_bin, run_sum, fixed_scale);
            run_bin = select(run_bin, (lane_int)(-1), stop);
        }
        ++k;
    }
    flush_sums(local_sum, lane_bits(run_bin >= 0), run_bin, run_sum, fixed_scale);
    for (int l = 0; l < 16; ++l) {
        const ulong ray_opacity = (ulong)((1.0 - transmittance[l]) * fixed_scale + 0.5);
        if (ray_opacity) local_extra[VH_EXTRA_OPACITY] += ray_opacity;
    }
    local_extra[VH_EXTRA_TERMINATED] += popcount(lane_bits(terminated));
    local_extra[VH_EXTRA_SAMPLED] += sampled;
    local_extra[VH_EXTRA_COMPOSITED] += composited;
}

/* Global size (W', H', V) in work-items of one item per group, each marching a VH_TILE_W x VH_TILE_H tile of rays in
   packets of VH_PACKET_W x VH_PACKET_H. Arguments as visibility.cl's visibility_histogram (brick_codes: per TF row,
   one union row for per-slice tables, a class code per brick), and clear_reach of brick_clear_reach beside the
   codes; out_count and local_count are not touched (the caller has the counts). out_sum: V x bins; out_extra:
   V x VH_EXTRA_COUNT. */
__kernel void visibility_histogram_packet_sums(__global const VOXEL_T* volume, __global const real2* tf,
                                               __global const ushort2* class_lut, __global const VhView* views,
                                               const VhLaunch launch, __global ulong* out_sum,
                                               __global ulong* out_count, __global ulong* out_extra,
                                               __global const int* brick_codes, __global const int* clear_reach,
                                               __local ulong* local_sum,
                                               __local uint* local_count, __local ulong* local_extra) {
    const int view = get_global_id(2);
    const int bins = launch.bins;
    for (int i = 0; i < bins; ++i) local_sum[i] = 0;
    for (int i = 0; i < VH_EXTRA_COUNT; ++i) local_extra[i] = 0;
    const double fixed_scale = (double)launch.fixed_scale;
    __global const VhView* v = &views[view];
    const int a_tile = (int)get_global_id(0) * VH_TILE_W, b_tile = (int)get_global_id(1) * VH_TILE_H;
    for (int pb = 0; pb < VH_TILE_H; pb += VH_PACKET_H)
        for (int pa = 0; pa < VH_TILE_W; pa += VH_PACKET_W)
            if (a_tile + pa < launch.width && b_tile + pb < launch.height)
                march_packet_sums(volume, tf, class_lut, v, &launch, a_tile + pa, b_tile + pb, local_sum, local_extra,
                                  fixed_scale, brick_codes, clear_reach);
    __global ulong* view_sum = out_sum + (size_t)view * bins;
    for (int i = 0; i < bins; ++i)
        if (local_sum[i]) atom_add(&view_sum[i], local_sum[i]);
    for (int i = 0; i < VH_EXTRA_COUNT; ++i)
        if (local_extra[i]) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + i], local_extra[i]);
}

/* One pass of the max-norm distance, in bricks, from every brick to the nearest brick that is not clear, capped at
   VH_REACH_CAP (a separable transform: along x from the class codes, then along y and z from the previous pass).
   Global size: bricks x TF rows. A brick that is not clear has 0; every brick closer than r to one of reach r is
   clear, so a ray may go on until it leaves that cube of bricks (march_packet_sums). */
#ifndef VH_REACH_CAP
#define VH_REACH_CAP 16
#endif
__kernel void brick_clear_reach(__global const int* from, const int axis, const int nbx, const int nby,
                                const int nbz, const int brick_total, __global int* to) {
    const int i = get_global_id(0), row = get_global_id(1);
    if (i >= brick_total) return;
    __global const int* in = from + (size_t)row * brick_total;
    const int3 nb = (int3)(nbx, nby, nbz);
    const int3 at = (int3)(i % nbx, (i / nbx) % nby, i / (nbx * nby));
    const int n = axis == 0 ? nb.x : axis == 1 ? nb.y : nb.z, here = axis == 0 ? at.x : axis == 1 ? at.y : at.z;
    const int stride = axis == 0 ? 1 : axis == 1 ? nb.x : nb.x * nb.y;
    int best = VH_REACH_CAP;
    for (int d = -VH_REACH_CAP + 1; d < VH_REACH_CAP; ++d) {
        const int c = here + d;
        if (c < 0 || c >= n) continue;
        const int v = in[i + d * stride];
        /* the first pass reads class codes: distance 0 at a brick that is not clear */
        const int g = axis == 0 ? ((v & VH_BRICK_CLEAR) ? VH_REACH_CAP : 0) : v;
        best = min(best, max(d < 0 ? -d : d, g));
    }
    to[(size_t)row * brick_total + i] = best;
}

/* 16-lane helpers of the packet kernels visibility_packet.cl and visibility_packet_sums.cl (gathers, voxel pairs,
   classification, lane masks): one copy, so the two kernels compute a value bitwise alike. Needs VOXEL_T,
   VH_VOXEL_* and vh_types.h. */
#ifndef VH_PACKET_LANES_H
#define VH_PACKET_LANES_H

/* The packet kernels' own build options (kernel_config.cpp, visibility_packet_build_options), with their defaults
   (the value-table ones are in vh_sampling.h). */
#ifndef VH_PACKET_W
#define VH_PACKET_W 16 /* lanes of a packet along a; VH_PACKET_W * VH_PACKET_H == 16 */
#endif
#define VH_PACKET_H (16 / VH_PACKET_W)

/* Hardware gathers (AVX-512) where the compiler targets them; element-wise loads elsewhere (same values). */
#if defined(__AVX512F__) && defined(__AVX512DQ__) && !defined(VH_NO_GATHER)
#define VH_GATHER 1
#else
#define VH_GATHER 0
#endif

/* Software prefetch of the voxels VH_PREFETCH steps ahead (0: none). The gathers' hardware prefetch does not follow a
   ray, and along an axis view every step enters a new slice (docs/performance.md, "Packets of rays"). Prefetches
   change no value. */
#ifndef VH_PREFETCH
#define VH_PREFETCH 8
#endif

typedef double16 lane_real;
typedef float16 lane_float;
typedef int16 lane_int;

/* The 16 lanes of `expr(s)` for each component selector s, as one vector of type T. */
#define VH_LANES16(T, E)                                                                                           \
    (T)(E(s0), E(s1), E(s2), E(s3), E(s4), E(s5), E(s6), E(s7), E(s8), E(s9), E(sA), E(sB), E(sC), E(sD), E(sE), \
        E(sF))

/* 32-bit words at byte offsets `offsets` from `base` (every offset readable). */
inline lane_int gather_words(__global const void* base, lane_int offsets) {
#if VH_GATHER
    return __builtin_ia32_gathersiv16si((lane_int)(0), base, offsets, (short)-1, 1);
#else
    __global const uchar* bytes = (__global const uchar*)base;
#define VH_WORD(s) (int)vload4(0, bytes + offsets.s).s0 | ((int)vload4(0, bytes + offsets.s).s1 << 8) | \
                       ((int)vload4(0, bytes + offsets.s).s2 << 16) | ((int)vload4(0, bytes + offsets.s).s3 << 24)
    return VH_LANES16(lane_int, VH_WORD);
#undef VH_WORD
#endif
}

/* p[index] for 16 lanes of doubles. */
inline lane_real gather_doubles(__global const double* p, lane_int index) {
#if VH_GATHER
    const double8 lo = __builtin_ia32_gathersiv8df((double8)(0), p, index.lo, (char)-1, 8);
    const double8 hi = __builtin_ia32_gathersiv8df((double8)(0), p, index.hi, (char)-1, 8);
    return (lane_real)(lo, hi);
#else
#define VH_DOUBLE_AT(s) p[index.s]
    return VH_LANES16(lane_real, VH_DOUBLE_AT);
#undef VH_DOUBLE_AT
#endif
}

/* p[index] for 16 lanes of doubles in local memory (the fused value table). */
inline lane_real gather_local_doubles(__local const double* p, lane_int index) {
#if VH_GATHER
    const double8 lo = __builtin_ia32_gathersiv8df((double8)(0), p, index.lo, (char)-1, 8);
    const double8 hi = __builtin_ia32_gathersiv8df((double8)(0), p, index.hi, (char)-1, 8);
    return (lane_real)(lo, hi);
#else
#define VH_DOUBLE_AT(s) p[index.s]
    return VH_LANES16(lane_real, VH_DOUBLE_AT);
#undef VH_DOUBLE_AT
#endif
}

/* The voxel at index r and its +x neighbour r + sx (sx is 0 or 1), as floats, exactly as load_voxel converts them.
   Bytes and 16-bit voxels come from one 32-bit word per lane, read inside the volume of `count` voxels. */
inline void voxel_pair(__global const VOXEL_T* volume, lane_int r, int sx, int count, lane_float* c0, lane_float* c1) {
#if defined(VH_VOXEL_FLOAT)
    *c0 = as_float16(gather_words(volume, r << 2));
    *c1 = sx ? as_float16(gather_words(volume, (r + sx) << 2)) : *c0;
#else
    const lane_int at = min(r, (lane_int)(count - (int)(4 / sizeof(VOXEL_T))));
    const lane_int word = gather_words(volume, at * (int)sizeof(VOXEL_T));
    const lane_int shift = (r - at) * (int)(8 * sizeof(VOXEL_T));
    const lane_int first = word >> shift;
#if defined(VH_VOXEL_UCHAR)
    *c0 = convert_float16(first & 0xff);
    *c1 = sx ? convert_float16((first >> 8) & 0xff) : *c0;
#elif defined(VH_VOXEL_USHORT)
    *c0 = convert_float16(first & 0xffff);
    *c1 = sx ? convert_float16((first >> 16) & 0xffff) : *c0;
#else /* short */
    *c0 = convert_float16((first << 16) >> 16);
    *c1 = sx ? convert_float16(first >> 16) : *c0;
#endif
#endif
}

/* The voxel at index r as an int (bytes and 16-bit voxels; the value-table path). */
inline lane_int voxel_int(__global const VOXEL_T* volume, lane_int r, int count) {
    const lane_int at = min(r, (lane_int)(count - (int)(4 / sizeof(VOXEL_T))));
    const lane_int first = gather_words(volume, at * (int)sizeof(VOXEL_T)) >> ((r - at) * (int)(8 * sizeof(VOXEL_T)));
#if defined(VH_VOXEL_UCHAR)
    return first & 0xff;
#elif defined(VH_VOXEL_USHORT)
    return first & 0xffff;
#else
    return (first << 16) >> 16;
#endif
}

/* Prefetches the voxel rows that lanes 0, 4, 8 and 12 (one per packet row when the packet is 4 x 4) and the row
   after lane 15's will read at voxel index `ahead` (clamped into the volume). */
inline void prefetch_rows(__global const VOXEL_T* volume, lane_int ahead, int row_step, int count) {
    const lane_int at = clamp(ahead, 0, count - 1);
    __builtin_prefetch(volume + at.s0);
    __builtin_prefetch(volume + at.s4);
    __builtin_prefetch(volume + at.s8);
    __builtin_prefetch(volume + at.sC);
    __builtin_prefetch(volume + min(at.sF + row_step, count - 1));
}

/* visibility.cl's classify for 16 lanes: trunc(double(rel) * factor / span) clamped to [0, top]. */
inline lane_int classify_lanes(lane_float rel, float factor, float span, int top) {
    if (!(span > 0.0f)) return (lane_int)(0);
    return convert_int16(clamp(convert_double16(rel) * (double)factor / (double)span, 0.0, (double)top));
}

#ifdef VH_BRICK
/* Bricks per axis (render/brick_grid.hpp, brick_counts). */
inline int3 brick_counts(int3 dims) { return (max(dims - 1, (int3)(1)) + VH_BRICK - 1) / VH_BRICK; }
#endif

/* Bit l set where lane l of mask (0 or -1 per lane) is set. */
inline uint lane_bits(lane_int mask) {
#if VH_GATHER
    return (ushort)__builtin_ia32_cvtd2mask512(mask);
#else
    const lane_int bit = (lane_int)(1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384, 32768);
    const int8 a = (mask & bit).lo | (mask & bit).hi;
    const int4 b = a.lo | a.hi;
    const int2 c = b.lo | b.hi;
    return (uint)(c.x | c.y);
#endif
}

/* VH_PREFETCH steps of a ray in voxel indices, rounded (only where to prefetch: no value depends on it; 0 without
   prefetch). */
inline int prefetch_ahead(real3 step, int3 dims) {
    return (int)rint(VH_PREFETCH * step.x) +
           dims.x * ((int)rint(VH_PREFETCH * step.y) + dims.y * (int)rint(VH_PREFETCH * step.z));
}

/* sample_field's clamped cell (ix, iy, iz) and weights (wx, wy, wz) of 16 lanes at positions (cx, cy, cz): one copy
   for trilinear_lanes, the axis packets' across-axis cell and the fetch-ahead march (vh_packet_trilinear.h). */
inline __attribute__((always_inline)) void trilinear_cell(lane_real cx, lane_real cy, lane_real cz, int3 dims,
                                                          int3 top_cell, lane_int* ix, lane_int* iy, lane_int* iz,
                                                          lane_float* wx, lane_float* wy, lane_float* wz) {
    const lane_real ccx = clamp(cx, 0.0, (double)(dims.x - 1)), ccy = clamp(cy, 0.0, (double)(dims.y - 1)),
                    ccz = clamp(cz, 0.0, (double)(dims.z - 1));
    *ix = min(convert_int16(ccx), top_cell.x);
    *iy = min(convert_int16(ccy), top_cell.y);
    *iz = min(convert_int16(ccz), top_cell.z);
    *wx = convert_float16(ccx - convert_double16(*ix));
    *wy = convert_float16(ccy - convert_double16(*iy));
    *wz = convert_float16(ccz - convert_double16(*iz));
}

/* sample_field, trilinear, for 16 lanes at positions (cx, cy, cz): the clamped cell, its weights and its 8 voxels
   (index strides sx, sy, sz of the +1 neighbours; the rows `ahead` voxels on prefetched when VH_PREFETCH). */
/* always_inline: without it PoCL's code for the oblique march ran ~12 % slower (bench_cref, u8 trilinear oblique). */
inline __attribute__((always_inline)) lane_float trilinear_lanes(__global const VOXEL_T* volume, lane_real cx,
                                                                 lane_real cy, lane_real cz, int3 dims, int3 top_cell,
                                                                 int sx, int sy, int sz, int count, int ahead) {
    lane_int ix, iy, iz;
    lane_float wx, wy, wz;
    trilinear_cell(cx, cy, cz, dims, top_cell, &ix, &iy, &iz, &wx, &wy, &wz);
    const lane_int base = ix + dims.x * (iy + dims.y * iz);
#if VH_PREFETCH
    prefetch_rows(volume, base + ahead, sy + sz, count);
#endif
    lane_float c000, c100, c010, c110, c001, c101, c011, c111;
    voxel_pair(volume, base, sx, count, &c000, &c100);
    voxel_pair(volume, base + sy, sx, count, &c010, &c110);
    voxel_pair(volume, base + sz, sx, count, &c001, &c101);
    voxel_pair(volume, base + sy + sz, sx, count, &c011, &c111);
    const lane_float c00 = mad(wx, c100 - c000, c000), c10 = mad(wx, c110 - c010, c010);
    const lane_float c01 = mad(wx, c101 - c001, c001), c11 = mad(wx, c111 - c011, c011);
    const lane_float c0 = mad(wy, c10 - c00, c00), c1 = mad(wy, c11 - c01, c01);
    return mad(wz, c1 - c0, c0);
}

/* The rays of the packet whose lane 0 is ray (a0, b0) (lane l: ray (a0 + l % VH_PACKET_W, b0 + l / VH_PACKET_W)):
   each lane's start and clipped sample range [first, last] (INT_MAX, -1 for a ray off the grid or missing the box),
   and the packet's range [k_lo, k_hi] (empty when no lane has a sample). Needs vh_rays.h and vh_sampling.h. */
inline void packet_rays(__global const VhView* v, const VhLaunch* launch, int a0, int b0, real3 step, real3 upper,
                        double* start_x, double* start_y, double* start_z, int* first_k, int* last_k, int* k_lo,
                        int* k_hi) {
    *k_lo = INT_MAX;
    *k_hi = -1;
    for (int l = 0; l < 16; ++l) {
        const int a = a0 + l % VH_PACKET_W, b = b0 + l / VH_PACKET_W;
        const real3 start = ray_start(v, a, b);
        start_x[l] = start.x;
        start_y[l] = start.y;
        start_z[l] = start.z;
        int first = 0, last = -1;
        if (!(a < launch->width && b < launch->height && clip_ray(start, step, upper, launch->samples, &first, &last))) {
            first = INT_MAX;
            last = -1;
        }
        first_k[l] = first;
        last_k[l] = last;
        *k_lo = min(*k_lo, first);
        *k_hi = max(*k_hi, last);
    }
}

#endif /* VH_PACKET_LANES_H */

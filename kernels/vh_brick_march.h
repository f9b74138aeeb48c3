/* Marching over the min/max brick grid (kernels/brick_grid.cl; docs/semantics.md, "Adaptive marching"): a brick's
   class code per TF row (kernel brick_class_codes) and the 3D-DDA that walks a ray's sample indices brick by brick.
   Shared by the adaptive marches of visibility.cl and slab_visibility.cl. */
#ifndef VH_BRICK_MARCH_H
#define VH_BRICK_MARCH_H

#include "vh_brick_codes.h"
#include "vh_ray_march.h"

#ifndef VH_ADAPTIVE
#define VH_ADAPTIVE 0 /* 1: the brick grid decides where to sample and composite (docs/semantics.md, Adaptive marching) */
#endif
#ifndef VH_BRICK
#define VH_BRICK 8 /* cells per brick edge of the brick grid (kernels/brick_grid.cl) */
#endif

#if VH_ADAPTIVE
/* Bricks per axis (render/brick_grid.hpp, brick_counts). */
inline int3 brick_counts(int3 dims) { return (max(dims - 1, (int3)(1)) + VH_BRICK - 1) / VH_BRICK; }

/* The (entry, bin) classes a brick's samples can take: lowest in .xy, highest in .zw. Trilinear values are convex
   combinations of the footprint's voxels, computed in float: the range is widened by 2^-19 of its magnitude, more
   than the rounding of the three lerps (a uniform brick interpolates exactly). */
inline int4 brick_classes(float2 range, __global const ushort2* class_lut, const VhLaunch* launch,
                          float inverse_span) {
#if VH_CLASS_LUT
    const ushort2 low = class_lut[(int)range.x + VH_LUT_OFFSET], high = class_lut[(int)range.y + VH_LUT_OFFSET];
    return (int4)(low.x, low.y, high.x, high.y);
#else
#if !VH_NEAREST
    if (range.x != range.y) {
        const float margin = fmax(fabs(range.x), fabs(range.y)) * 0x1.0p-19f;
        range = (float2)(range.x - margin, range.y + margin);
    }
#endif
    return (int4)(value_classes(range.x - launch->value_lo, launch, inverse_span),
                  value_classes(range.y - launch->value_lo, launch, inverse_span));
#endif
}

/* A brick's class code (kernel brick_class_codes, one per brick and TF row): VH_BRICK_CLEAR when every TF entry its
   range meets has opacity 0; in the bits below it, 1 + the bin of all its samples, or 0 when they can fall in
   several bins. */
inline int brick_code_bin(int code) { return (code & VH_BRICK_BIN_MASK) - 1; }

/* Component `o + (k + 0.5) * st` of sample k's position: the loop's own arithmetic (vector operations act per
   component, no contraction), so a comparison here decides exactly as one on the sample's position. */
inline real axis_position(real o, real st, int k) { return o + ((real)k + (real)0.5) * st; }

/* 3D-DDA over the brick grid in sample indices: the first sample index in [from, last + 1] whose position along one
   axis lies beyond the brick j of that axis in the ray's direction (last + 1 when none; never for the end bricks,
   which extend to the box faces). Brick j starts at base + j * VH_BRICK (base: an integer, the first layer of a
   slab's buffer along z, else 0), so the comparisons are made on the position itself. Positions are monotone in
   k, so an estimate checked at both ends is exact. */
inline int next_crossing_from(real o, real st, real inverse_st, real base, int j, int nb, int from, int last) {
    real estimate;
    real boundary;
    if (st > 0 && j < nb - 1) {
        boundary = base + (real)((j + 1) * VH_BRICK);
        estimate = ceil((boundary - o) * inverse_st - (real)0.5);
    } else if (st < 0 && j > 0) {
        boundary = base + (real)(j * VH_BRICK);
        estimate = floor((boundary - o) * inverse_st - (real)0.5) + 1;
    } else {
        return last + 1;
    }
    int k = (int)clamp(estimate, (real)from, (real)(last + 1));
    if (st > 0) {
        while (k > from && axis_position(o, st, k - 1) >= boundary) --k;
        while (k <= last && axis_position(o, st, k) < boundary) ++k;
    } else {
        while (k > from && axis_position(o, st, k - 1) < boundary) --k;
        while (k <= last && axis_position(o, st, k) >= boundary) ++k;
    }
    return k;
}

/* next_crossing_from of a grid that starts at 0. */
inline int next_crossing(real o, real st, real inverse_st, int j, int nb, int from, int last) {
    return next_crossing_from(o, st, inverse_st, (real)0, j, nb, from, last);
}

/* Brick of sample position c along one axis: clamp(floor(c / VH_BRICK), 0, nb - 1) (VH_BRICK a power of two). */
inline int axis_brick(real c, int nb) { return clamp((int)floor(c * (real)(1.0 / VH_BRICK)), 0, nb - 1); }

/* The class code of every brick (global size: bricks x TF rows of alpha_prefix), from its (min, max) in `bricks` and
   per row entries + 1 counts of the entries below each with opacity > 0 in `alpha_prefix` (one union row for
   per-slice tables): VH_BRICK_CLEAR when no entry its range meets has opacity > 0, and 1 + its bin when its samples
   all fall in one bin (0 otherwise). Once per launch, so the march reads one int per brick. */
__kernel void brick_class_codes(__global const float2* bricks, __global const ushort2* class_lut, const VhLaunch launch,
                                __global const int* alpha_prefix, const int brick_total, __global int* codes) {
    const int i = get_global_id(0), row = get_global_id(1);
    if (i >= brick_total) return;
    const float span = launch.value_span;
    const float inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
    const int4 classes = brick_classes(bricks[i], class_lut, &launch, inverse_span);
    __global const int* prefix = alpha_prefix + (size_t)row * (launch.entries + 1);
    const bool clear = prefix[classes.z + 1] == prefix[classes.x];
    codes[(size_t)row * brick_total + i] = (clear ? VH_BRICK_CLEAR : 0) | (classes.y == classes.w ? classes.y + 1 : 0);
}
#endif /* VH_ADAPTIVE */

#endif /* VH_BRICK_MARCH_H */

/* Visibility-histogram kernel (docs/semantics.md): one work-item marches one ray front to back; work-groups reduce into
   local fixed-point histograms and flush them into per-view global bins with integer atomics (order-independent). */
#include "vh_types.h"

#include "vh_rays.h"
#include "vh_sampling.h"
#ifndef VH_CLASS_LUT
#define VH_CLASS_LUT 0 /* 1: nearest sampling of integer voxels; (entry, bin) of every voxel value from a table */
#endif
#ifndef VH_LUT_OFFSET
#define VH_LUT_OFFSET 0 /* added to a voxel value to index the table (32768 for short) */
#endif
#ifndef VH_SHARED_LOCAL
#define VH_SHARED_LOCAL 1 /* 1: work-items of a group share the local histogram (atomics); 0: one item per group */
#endif

#if VH_SHARED_LOCAL
#define LOCAL_ADD_U64(p, x) atom_add((p), (x))
#define LOCAL_ADD_U32(p, x) atomic_add((p), (x))
#else
/* One work-item per group: the local histogram is private to it, so plain adds are exact and race-free. */
#define LOCAL_ADD_U64(p, x) (*(p) += (x))
#define LOCAL_ADD_U32(p, x) (*(p) += (x))
#endif

inline void flush_run(__local ulong* local_sum, __local uint* local_count, int bin, real sum, uint count,
                      real fixed_scale) {
    ulong fixed = (ulong)(sum * fixed_scale + (real)0.5);
    if (fixed) LOCAL_ADD_U64(&local_sum[bin], fixed);
    LOCAL_ADD_U32(&local_count[bin], count);
}

#ifndef VH_ADAPTIVE
#define VH_ADAPTIVE 0 /* 1: the brick grid decides where to sample and composite (docs/semantics.md, Adaptive marching) */
#endif
#ifndef VH_BRICK
#define VH_BRICK 8 /* cells per brick edge of the brick grid (kernels/brick_grid.cl) */
#endif

/* What one ray carries from sample to sample. */
typedef struct RayState {
    real transmittance;
#if !VH_DOUBLE
    real opacity; /* 1 - T tracked directly while small, where T itself would lose the tiny decrements */
    real opacity_carry, run_carry; /* Kahan compensation: long runs of tiny visibilities stay exact */
#endif
    real run_sum;
    uint run_count;
    int run_bin;
    bool live, terminated;
    uint sampled, composited; /* samples classified from the volume, samples that changed the sums (statistics) */
} RayState;

/* n samples of bin `bin` join the current run, or end it and start the next. */
inline void add_to_run(RayState* s, int bin, uint n, __local ulong* local_sum, __local uint* local_count,
                       real fixed_scale) {
    if (bin != s->run_bin) {
        if (s->run_bin >= 0) flush_run(local_sum, local_count, s->run_bin, s->run_sum, s->run_count, fixed_scale);
        s->run_bin = bin;
        s->run_sum = 0.0;
        s->run_count = 0;
#if !VH_DOUBLE
        s->run_carry = 0.0f;
#endif
    }
    s->run_count += n;
}

/* Front-to-back compositing of one sample whose corrected opacity is alpha.x > 0 (1 - it in alpha.y). */
inline void composite(RayState* s, real2 alpha) {
    const real visibility = s->transmittance * alpha.x;
    ++s->composited;
#if VH_DOUBLE
    s->run_sum += visibility;
    s->transmittance *= alpha.y;
#else
    {
        const real y = visibility - s->run_carry, t = s->run_sum + y;
        s->run_carry = (t - s->run_sum) - y;
        s->run_sum = t;
    }
    if (s->opacity < 0.5f) {
        const real y = visibility - s->opacity_carry, t = s->opacity + y;
        s->opacity_carry = (t - s->opacity) - y;
        s->opacity = t;
        s->transmittance = 1.0f - s->opacity;
    } else {
        s->transmittance *= alpha.y;
    }
#endif
}

/* (entry, bin) of a sample value relative to lo. */
inline int2 value_classes(float rel, const VhLaunch* launch, float inverse_span) {
    const int entry = classify(rel, (float)launch->entries, launch->value_span, inverse_span, launch->entries - 1);
    /* floor(x N) >> log2(N/B) == floor(x B) exactly when N/B is a power of two */
    const int bin = launch->bin_shift >= 0
                        ? entry >> launch->bin_shift
                        : classify(rel, (float)launch->bins, launch->value_span, inverse_span, launch->bins - 1);
    return (int2)(entry, bin);
}

/* Sample k of the ray at `position`: classified and counted, composited while the ray is live (early termination
   before the sample), unless its opacity is 0 or the ray is opaque (T == 0): such samples never touch the sums
   (docs/semantics.md, Accumulation), and `transparent` says the brick holds only such samples. */
inline void march_sample(__global const VOXEL_T* volume, __global const real2* tf_row_ptr,
                         __global const ushort2* class_lut, const VhLaunch* launch, float inverse_span, int3 dims,
                         int k, real3 position, bool transparent, RayState* s, __local ulong* local_sum,
                         __local uint* local_count, real fixed_scale) {
#if VH_CLASS_LUT
    const ushort2 value_class = class_lut[(int)volume[nearest_index(position, dims)] + VH_LUT_OFFSET];
    const int entry = value_class.x, bin = value_class.y;
#else
    const int2 classes = value_classes(sample_field(volume, position, dims) - launch->value_lo, launch, inverse_span);
    const int entry = classes.x, bin = classes.y;
#endif
    add_to_run(s, bin, 1, local_sum, local_count, fixed_scale);
    if (!s->live) return;
    if (s->transmittance < launch->ert) {
        s->live = false;
        s->terminated = true;
        return;
    }
    if (transparent || s->transmittance == (real)0) return;
    if (launch->tf_row_kind == VH_TF_PER_SLICE)
        tf_row_ptr += (size_t)min(k, launch->tf_rows - 1) * launch->entries; /* the caller passes row 0 */
    const real2 alpha = tf_row_ptr[entry];
    if (alpha.x != (real)0) composite(s, alpha);
}

#if VH_ADAPTIVE
/* Bricks per axis (render/brick_grid.hpp, brick_counts). */
inline int3 brick_counts(int3 dims) { return (max(dims - 1, (int3)(1)) + VH_BRICK - 1) / VH_BRICK; }

/* Whether position c lies in the brick whose cells span [lower, upper) per axis (infinite at the box faces). */
inline bool in_brick(real3 c, real3 lower, real3 upper) { return all(c >= lower) && all(c < upper); }

/* The last sample index in [k, last] of the ray whose samples from k on stay in the brick of sample k (positions are
   monotone in k per axis, so the brick's samples form an interval): a slab estimate, then each end checked with the
   loop's own position arithmetic, as clip_ray does for the box. */
inline int brick_last_sample(real3 start, real3 step, real3 inverse_step, real3 lower, real3 upper, int k,
                             int last) {
    real limit = (real)last;
    const real st[3] = {step.x, step.y, step.z}, o[3] = {start.x, start.y, start.z};
    const real inv[3] = {inverse_step.x, inverse_step.y, inverse_step.z};
    const real lo[3] = {lower.x, lower.y, lower.z}, up[3] = {upper.x, upper.y, upper.z};
    for (int a = 0; a < 3; ++a) { /* an estimate only: the checks below make it exact */
        if (st[a] > 0 && up[a] < INFINITY) limit = fmin(limit, ceil((up[a] - o[a]) * inv[a] - (real)0.5) - 1);
        if (st[a] < 0 && lo[a] > -INFINITY) limit = fmin(limit, floor((lo[a] - o[a]) * inv[a] - (real)0.5));
    }
    int k_end = (int)clamp(limit, (real)k, (real)last);
    while (k_end > k && !in_brick(start + ((real)k_end + (real)0.5) * step, lower, upper)) --k_end;
    while (k_end < last && in_brick(start + ((real)(k_end + 1) + (real)0.5) * step, lower, upper)) ++k_end;
    return k_end;
}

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
#endif

/* Marches one ray and adds its runs to the local histogram. With VH_ADAPTIVE the ray goes brick by brick
   (kernels/brick_grid.cl): a brick whose samples all fall in one bin is counted without sampling when none of them
   would change the sums (every TF entry its range meets has opacity 0, alpha_prefix[e] counting the entries below e
   with opacity > 0; or the ray is opaque or terminated); otherwise its samples are marched one by one. Both ways give
   the same sums, counts and runs, bit for bit. */
inline void march_ray(__global const VOXEL_T* volume, __global const real2* tf, __global const ushort2* class_lut,
                      __global const VhView* v, const VhLaunch* launch, int a, int b, __local ulong* local_sum,
                      __local uint* local_count, __local ulong* local_extra, real fixed_scale,
                      __global const float2* bricks, __global const int* alpha_prefix) {
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(v->step, v->step_lo);
    const real3 start = ray_start(v, a, b);
    int first = 0, last = -1;
    if (!clip_ray(start, step, upper, launch->samples, &first, &last)) return;
    const int entries = launch->entries;
    const float span = launch->value_span;
    const float inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
    const int tf_row = launch->tf_row_kind == VH_TF_PER_VIEW ? min(v->view_index, launch->tf_rows - 1) : 0;
    __global const real2* tf_row_ptr = tf + (size_t)tf_row * entries;
    RayState s;
    s.transmittance = 1.0;
#if !VH_DOUBLE
    s.opacity = 0.0f;
    s.opacity_carry = 0.0f;
    s.run_carry = 0.0f;
#endif
    s.live = true;
    s.terminated = false;
    s.run_bin = -1;
    s.run_sum = 0.0;
    s.run_count = 0;
    s.sampled = 0;
    s.composited = 0;
#if VH_ADAPTIVE
    const int3 nb = brick_counts(dims);
    __global const int* prefix = alpha_prefix + (size_t)tf_row * (entries + 1); /* per-slice tables: the union row */
    const real3 inverse_step = (real)1 / step;
    int k = first;
    while (k <= last) {
        const real3 c = start + ((real)k + (real)0.5) * step;
        const int3 j = clamp(convert_int3(floor(c * (real)(1.0 / VH_BRICK))), (int3)(0), nb - 1);
        const real3 lower = (real3)(j.x == 0 ? -INFINITY : (real)(j.x * VH_BRICK),
                                    j.y == 0 ? -INFINITY : (real)(j.y * VH_BRICK),
                                    j.z == 0 ? -INFINITY : (real)(j.z * VH_BRICK));
        const real3 upper_cell = (real3)(j.x == nb.x - 1 ? INFINITY : (real)((j.x + 1) * VH_BRICK),
                                         j.y == nb.y - 1 ? INFINITY : (real)((j.y + 1) * VH_BRICK),
                                         j.z == nb.z - 1 ? INFINITY : (real)((j.z + 1) * VH_BRICK));
        const int k_end = brick_last_sample(start, step, inverse_step, lower, upper_cell, k, last);
        const int4 classes = brick_classes(bricks[j.x + nb.x * (j.y + nb.y * j.z)], class_lut, launch, inverse_span);
        const bool transparent = prefix[classes.z + 1] == prefix[classes.x];
        if (classes.y == classes.w && (transparent || !s.live || s.transmittance == (real)0)) {
            if (s.live && s.transmittance < launch->ert) { /* the test before the brick's first sample */
                s.live = false;
                s.terminated = true;
            }
            add_to_run(&s, classes.y, (uint)(k_end - k + 1), local_sum, local_count, fixed_scale);
            k = k_end + 1;
            continue;
        }
        s.sampled += (uint)(k_end - k + 1);
        for (; k <= k_end; ++k)
            march_sample(volume, tf_row_ptr, class_lut, launch, inverse_span, dims, k,
                         start + ((real)k + (real)0.5) * step, transparent, &s, local_sum, local_count, fixed_scale);
    }
#else
    s.sampled = (uint)(last - first + 1);
    for (int k = first; k <= last; ++k)
        march_sample(volume, tf_row_ptr, class_lut, launch, inverse_span, dims, k, start + ((real)k + (real)0.5) * step,
                     false, &s, local_sum, local_count, fixed_scale);
#endif
    if (s.run_bin >= 0) flush_run(local_sum, local_count, s.run_bin, s.run_sum, s.run_count, fixed_scale);
#if VH_DOUBLE
    const real ray_opacity_real = 1.0 - s.transmittance;
#else
    const real ray_opacity_real = s.opacity < 0.5f ? s.opacity : 1.0f - s.transmittance;
#endif
    const ulong ray_opacity = (ulong)(ray_opacity_real * fixed_scale + (real)0.5);
    if (ray_opacity) LOCAL_ADD_U64(&local_extra[VH_EXTRA_OPACITY], ray_opacity);
    if (s.terminated) LOCAL_ADD_U64(&local_extra[VH_EXTRA_TERMINATED], 1UL);
    LOCAL_ADD_U64(&local_extra[VH_EXTRA_SAMPLED], (ulong)s.sampled);
    LOCAL_ADD_U64(&local_extra[VH_EXTRA_COMPOSITED], (ulong)s.composited);
}

/* Global size (W', H', V) in work-items, each marching a VH_TILE_W x VH_TILE_H tile of rays (W', H' padded to the
   work-group size); local histograms hold `bins` entries. tf holds per entry (alpha corrected for the step,
   1 - corrected alpha), computed in double on the host and stored in the accumulation precision. bricks: the
   (min, max) brick grid; alpha_prefix: per TF row (one union row for per-slice tables) entries + 1 counts of the
   entries below each with opacity > 0 (both read only with VH_ADAPTIVE).
   out_sum / out_count: V x bins; out_extra: V x VH_EXTRA_COUNT. */
__kernel void visibility_histogram(__global const VOXEL_T* volume, __global const real2* tf,
                                   __global const ushort2* class_lut, __global const VhView* views, const VhLaunch launch,
                                   __global ulong* out_sum, __global ulong* out_count, __global ulong* out_extra,
                                   __global const float2* bricks, __global const int* alpha_prefix,
                                   __local ulong* local_sum, __local uint* local_count, __local ulong* local_extra) {
    const int view = get_global_id(2);
    const int lid = get_local_id(0) + get_local_size(0) * get_local_id(1);
    const int lsize = get_local_size(0) * get_local_size(1);
    const int bins = launch.bins;
    for (int i = lid; i < bins; i += lsize) {
        local_sum[i] = 0;
        local_count[i] = 0;
    }
    for (int i = lid; i < VH_EXTRA_COUNT; i += lsize) local_extra[i] = 0;
    barrier(CLK_LOCAL_MEM_FENCE);

    const real fixed_scale = (real)launch.fixed_scale;
    __global const VhView* v = &views[view];
    FOR_EACH_RAY_OF_TILE(a, b, launch.width, launch.height)
        march_ray(volume, tf, class_lut, v, &launch, a, b, local_sum, local_count, local_extra, fixed_scale, bricks,
                  alpha_prefix);
    barrier(CLK_LOCAL_MEM_FENCE);
    __global ulong* view_sum = out_sum + (size_t)view * bins;
    __global ulong* view_count = out_count + (size_t)view * bins;
    for (int i = lid; i < bins; i += lsize) {
        if (local_sum[i]) atom_add(&view_sum[i], local_sum[i]);
        if (local_count[i]) atom_add(&view_count[i], (ulong)local_count[i]);
    }
    for (int i = lid; i < VH_EXTRA_COUNT; i += lsize)
        if (local_extra[i]) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + i], local_extra[i]);
}

/* Ceiling for benchmarks: the same ray grid, clipping and sampling with no classification or histogram; each
   work-item writes the sum of its samples so the compiler cannot drop them. */
__kernel void sample_only(__global const VOXEL_T* volume, __global const VhView* views, const VhLaunch launch,
                          __global float* out) {
    const int3 dims = (int3)(launch.dims[0], launch.dims[1], launch.dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    __global const VhView* v = &views[get_global_id(2)];
    const real3 step = view_vector(v->step, v->step_lo);
    float total = 0.0f;
    FOR_EACH_RAY_OF_TILE(a, b, launch.width, launch.height) {
        const real3 start = ray_start(v, a, b);
        int first = 0, last = -1;
        if (!clip_ray(start, step, upper, launch.samples, &first, &last)) continue;
        for (int k = first; k <= last; ++k) total += sample_field(volume, start + ((real)k + (real)0.5) * step, dims);
    }
    out[get_global_id(0) + get_global_size(0) * (get_global_id(1) + get_global_size(1) * get_global_id(2))] = total;
}

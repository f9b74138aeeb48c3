/* Visibility-histogram kernel (docs/semantics.md): one work-item marches one ray front to back; work-groups reduce into
   local fixed-point histograms and flush them into per-view global bins with integer atomics (order-independent). */
#include "vh_types.h"

#include "vh_brick_codes.h"
#include "vh_rays.h"
#include "vh_sampling.h"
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
#ifndef VH_SUMS_ONLY
#define VH_SUMS_ONLY 0 /* 1 (with VH_ADAPTIVE): the counts come from a count cache; only the sums are made */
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
/* (entry, bin) of the sample at `position`. */
inline int2 sample_classes(__global const VOXEL_T* volume, __global const ushort2* class_lut, const VhLaunch* launch,
                           float inverse_span, int3 dims, real3 position) {
#if VH_CLASS_LUT
    const ushort2 value_class = class_lut[(int)volume[nearest_index(position, dims)] + VH_LUT_OFFSET];
    return (int2)(value_class.x, value_class.y);
#else
    return value_classes(sample_field(volume, position, dims) - launch->value_lo, launch, inverse_span);
#endif
}

inline void march_sample(__global const VOXEL_T* volume, __global const real2* tf_row_ptr,
                         __global const ushort2* class_lut, const VhLaunch* launch, float inverse_span, int3 dims,
                         int k, real3 position, bool transparent, RayState* s, __local ulong* local_sum,
                         __local uint* local_count, real fixed_scale) {
    const int2 classes = sample_classes(volume, class_lut, launch, inverse_span, dims, position);
    const int entry = classes.x, bin = classes.y;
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
   which extend to the box faces). Positions are monotone in k, so an estimate checked at both ends is exact. */
inline int next_crossing(real o, real st, real inverse_st, int j, int nb, int from, int last) {
    real estimate;
    real boundary;
    if (st > 0 && j < nb - 1) {
        boundary = (real)((j + 1) * VH_BRICK);
        estimate = ceil((boundary - o) * inverse_st - (real)0.5);
    } else if (st < 0 && j > 0) {
        boundary = (real)(j * VH_BRICK);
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

/* Brick of sample position c along one axis: clamp(floor(c / VH_BRICK), 0, nb - 1) (VH_BRICK a power of two). */
inline int axis_brick(real c, int nb) { return clamp((int)floor(c * (real)(1.0 / VH_BRICK)), 0, nb - 1); }
#endif

/* Marches one ray and adds its runs to the local histogram. With VH_ADAPTIVE the ray goes brick by brick
   (kernels/brick_grid.cl; class codes of brick_class_codes): a brick whose samples all fall in one bin is counted without sampling when none of them
   would change the sums (every TF entry its range meets has opacity 0, alpha_prefix[e] counting the entries below e
   with opacity > 0; or the ray is opaque or terminated); otherwise its samples are marched one by one. Both ways give
   the same sums, counts and runs, bit for bit. */
inline void march_ray(__global const VOXEL_T* volume, __global const real2* tf, __global const ushort2* class_lut,
                      __global const VhView* v, const VhLaunch* launch, int a, int b, __local ulong* local_sum,
                      __local uint* local_count, __local ulong* local_extra, real fixed_scale,
                      __global const int* brick_codes) {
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
    /* Brick by brick along the ray with a 3D-DDA in sample indices (next_crossing): each brick's samples are the
       interval [k, k_next) exactly, and its class code is one load (computed per launch by brick_class_codes). */
    const int3 nb = brick_counts(dims);
    __global const int* codes = brick_codes + (size_t)tf_row * ((size_t)nb.x * nb.y * nb.z); /* per-slice: union */
    const real3 inverse_step = (real)1 / step;
    const real3 c_first = start + ((real)first + (real)0.5) * step;
    int jx = axis_brick(c_first.x, nb.x), jy = axis_brick(c_first.y, nb.y), jz = axis_brick(c_first.z, nb.z);
    const int dx = step.x > 0 ? 1 : -1, dy = step.y > 0 ? 1 : -1, dz = step.z > 0 ? 1 : -1;
    int kx = next_crossing(start.x, step.x, inverse_step.x, jx, nb.x, first, last);
    int ky = next_crossing(start.y, step.y, inverse_step.y, jy, nb.y, first, last);
    int kz = next_crossing(start.z, step.z, inverse_step.z, jz, nb.z, first, last);
    int k = first;
#if VH_SUMS_ONLY
    /* The counts are known (a count cache): only the sums are made here. Samples whose opacity is 0, or after the
       ray is opaque or terminated, never touch the sums (docs/semantics.md, "Accumulation"), so clear bricks are
       skipped and the ray stops at T = 0 (or T < ert: terminated when a sample follows). A run whose sum is 0 is
       forgotten (run_bin -1): it adds nothing wherever it ends. An open run with a sum goes on through a clear
       brick only while the samples stay in its bin, so runs end where the full march ends them. */
    bool going = true;
    if (s.transmittance < launch->ert) { /* ert > 1: the first sample terminates the ray */
        s.live = false;
        s.terminated = true;
        going = false;
    }
    while (going) {
        const int k_next = min(min(kx, ky), kz);
        const int code = codes[jx + nb.x * (jy + nb.y * jz)];
        if (code & VH_BRICK_CLEAR) {
            if (s.run_bin >= 0 && s.run_sum == (real)0) s.run_bin = -1;
            if (s.run_bin >= 0) {
                const int one_bin = brick_code_bin(code);
                int bin = one_bin;
                for (; one_bin < 0 && k < k_next; ++k) { /* until the samples leave the run's bin */
                    ++s.sampled;
                    bin = sample_classes(volume, class_lut, launch, inverse_span, dims,
                                         start + ((real)k + (real)0.5) * step).y;
                    if (bin != s.run_bin) break;
                }
                if (bin != s.run_bin) {
                    flush_run(local_sum, local_count, s.run_bin, s.run_sum, s.run_count, fixed_scale);
                    s.run_bin = -1;
                }
            }
        } else {
            for (; k < k_next; ++k) {
                ++s.sampled;
                const int2 classes = sample_classes(volume, class_lut, launch, inverse_span, dims,
                                                    start + ((real)k + (real)0.5) * step);
                add_to_run(&s, classes.y, 0, local_sum, local_count, fixed_scale);
                __global const real2* row = tf_row_ptr;
                if (launch->tf_row_kind == VH_TF_PER_SLICE) row += (size_t)min(k, launch->tf_rows - 1) * entries;
                const real2 alpha = row[classes.x];
                if (alpha.x == (real)0) continue;
                composite(&s, alpha);
                if (s.transmittance < launch->ert || s.transmittance == (real)0) {
                    s.terminated = s.transmittance < launch->ert && k < last;
                    s.live = false;
                    going = false;
                    break;
                }
            }
        }
        k = k_next;
        if (k > last) break;
        while (kx == k) kx = next_crossing(start.x, step.x, inverse_step.x, jx += dx, nb.x, k, last);
        while (ky == k) ky = next_crossing(start.y, step.y, inverse_step.y, jy += dy, nb.y, k, last);
        while (kz == k) kz = next_crossing(start.z, step.z, inverse_step.z, jz += dz, nb.z, k, last);
    }
#else
    while (true) {
        const int k_next = min(min(kx, ky), kz);
        const int code = codes[jx + nb.x * (jy + nb.y * jz)];
        const bool transparent = code & VH_BRICK_CLEAR;
        const int one_bin = brick_code_bin(code);
        if (one_bin >= 0 && (transparent || !s.live || s.transmittance == (real)0)) {
            if (s.live && s.transmittance < launch->ert) { /* the test before the brick's first sample */
                s.live = false;
                s.terminated = true;
            }
            add_to_run(&s, one_bin, (uint)(k_next - k), local_sum, local_count, fixed_scale);
        } else {
            s.sampled += (uint)(k_next - k);
            for (; k < k_next; ++k)
                march_sample(volume, tf_row_ptr, class_lut, launch, inverse_span, dims, k,
                             start + ((real)k + (real)0.5) * step, transparent, &s, local_sum, local_count,
                             fixed_scale);
        }
        k = k_next;
        if (k > last) break;
        while (kx == k) kx = next_crossing(start.x, step.x, inverse_step.x, jx += dx, nb.x, k, last);
        while (ky == k) ky = next_crossing(start.y, step.y, inverse_step.y, jy += dy, nb.y, k, last);
        while (kz == k) kz = next_crossing(start.z, step.z, inverse_step.z, jz += dz, nb.z, k, last);
    }
#endif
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
   1 - corrected alpha), computed in double on the host and stored in the accumulation precision. brick_codes: per
   TF row (one union row for per-slice tables) a class code per brick (brick_class_codes; read only with
   VH_ADAPTIVE). With VH_SUMS_ONLY out_count holds nothing of use (the caller has the counts).
   out_sum / out_count: V x bins; out_extra: V x VH_EXTRA_COUNT. */
__kernel void visibility_histogram(__global const VOXEL_T* volume, __global const real2* tf,
                                   __global const ushort2* class_lut, __global const VhView* views, const VhLaunch launch,
                                   __global ulong* out_sum, __global ulong* out_count, __global ulong* out_extra,
                                   __global const int* brick_codes,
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
        march_ray(volume, tf, class_lut, v, &launch, a, b, local_sum, local_count, local_extra, fixed_scale,
                  brick_codes);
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

#if VH_ADAPTIVE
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
#endif

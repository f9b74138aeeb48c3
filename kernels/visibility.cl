/* Visibility-histogram kernel (docs/semantics.md): one work-item marches one ray front to back; work-groups reduce into
   local fixed-point histograms and flush them into per-view global bins with integer atomics (order-independent). */
#include "vh_types.h"

#include "vh_brick_march.h"
#include "vh_ray_march.h"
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

#ifndef VH_SUMS_ONLY
#define VH_SUMS_ONLY 0 /* 1 (with VH_ADAPTIVE): the counts come from a count cache; only the sums are made */
#endif

/* n samples of bin `bin` join the current run, or end it and start the next. */
inline void add_to_run(RayState* s, int bin, uint n, __local ulong* local_sum, __local uint* local_count,
                       real fixed_scale) {
    if (bin != s->run_bin) {
        if (s->run_bin >= 0) flush_run(local_sum, local_count, s->run_bin, s->run_sum, s->run_count, fixed_scale);
        restart_run(s, bin);
    }
    s->run_count += n;
}

/* Sample k of the ray at `position`: classified and counted, composited while the ray is live (early termination
   before the sample), unless its opacity is 0 or the ray is opaque (T == 0): such samples never touch the sums
   (docs/semantics.md, Accumulation), and `transparent` says the brick holds only such samples. */
inline void march_sample(__global const VOXEL_T* volume, __global const real2* tf_row_ptr,
                         __global const ushort2* class_lut, const VhLaunch* launch, float inverse_span, int3 dims,
                         int k, real3 position, bool transparent, RayState* s, __local ulong* local_sum,
                         __local uint* local_count, real fixed_scale) {
    const int2 classes = sample_classes(volume, class_lut, launch, inverse_span, dims, position);
    add_to_run(s, classes.y, 1, local_sum, local_count, fixed_scale);
    composite_sample(s, launch, tf_row_ptr, k, classes.x, transparent);
}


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

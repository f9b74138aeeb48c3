/* Visibility histograms of a volume cut into depth slabs along z (docs/scale-out.md): one launch per slab over the
   slab's voxels (with one ghost layer each side for trilinear sampling). Sample k of a ray belongs to the slab whose
   z range [z_lo, z_hi) holds its position start + (k + 0.5) step, computed with the arithmetic of march_ray
   (visibility.cl), so every sample is counted once and sampled exactly as in the single-volume march. A ray's state
   between slabs lives in `state`: carried whole (T, the open run, compensations, flags: the result then equals the
   single-volume march bit for bit when the slabs run in the order the rays cross them), or restarted from an
   incoming transmittance (two passes: each slab from T = 1, then from the exclusive product of the slabs in front). */
#include "vh_types.h"

#include "vh_rays.h"
#include "vh_sampling.h"

/* Per ray: reals T, opacity (1 - T tracked while small, float kernels), opacity compensation, run compensation, run
   sum, incoming opacity (restart mode, double); ints run bin, run count, live, terminated. */
#define VH_SLAB_REALS 6
#define VH_SLAB_INTS 4

inline real sample_z(real3 start, real3 step, int k) { return (start + ((real)k + (real)0.5) * step).z; }

/* The samples [*k0, *k1] of [first, last] whose z lies in [z_lo, z_hi): z(k) is monotone in k, so the range is
   contiguous; found by a division, then checked with the loop's own arithmetic. */
inline bool slab_samples(real3 start, real3 step, int first, int last, real z_lo, real z_hi, int* k0, int* k1) {
    if (step.z == (real)0) {
        const real z = sample_z(start, step, first);
        *k0 = first;
        *k1 = last;
        return z >= z_lo && z < z_hi;
    }
    const bool up = step.z > (real)0;
    /* ascending z: [k0, k1] = {k : z_lo <= z(k) < z_hi}; descending: the same set, walked from the other end */
    const real enter = up ? z_lo : z_hi, leave = up ? z_hi : z_lo;
    int a = first, b = last;
    if (isfinite(enter)) {
        real guess = (enter - start.z) / step.z - (real)0.5;
        a = (int)clamp(floor(guess), (real)first, (real)last);
        if (up) {
            while (a > first && sample_z(start, step, a - 1) >= z_lo) --a;
            while (a <= last && sample_z(start, step, a) < z_lo) ++a;
        } else {
            while (a > first && sample_z(start, step, a - 1) < z_hi) --a;
            while (a <= last && sample_z(start, step, a) >= z_hi) ++a;
        }
    }
    if (isfinite(leave)) {
        real guess = (leave - start.z) / step.z - (real)0.5;
        b = (int)clamp(ceil(guess), (real)first, (real)last);
        if (up) {
            while (b < last && sample_z(start, step, b + 1) < z_hi) ++b;
            while (b >= first && sample_z(start, step, b) >= z_hi) --b;
        } else {
            while (b < last && sample_z(start, step, b + 1) >= z_lo) ++b;
            while (b >= first && sample_z(start, step, b) < z_lo) --b;
        }
    }
    *k0 = a;
    *k1 = b;
    return a <= b;
}

inline void slab_flush(__global ulong* sum, __global ulong* count, int bin, real run_sum, uint run_count,
                       real fixed_scale) {
    const ulong fixed = (ulong)(run_sum * fixed_scale + (real)0.5);
    if (fixed) atom_add(&sum[bin], fixed);
    atom_add(&count[bin], (ulong)run_count);
}

/* Global size (W', H', V) as visibility_histogram; `state` holds VH_SLAB_REALS reals and VH_SLAB_INTS ints per ray
   (view-major); out_sum / out_count: V x bins, out_extra: V x VH_EXTRA_COUNT, added to across the slabs' launches. */
__kernel void slab_histogram(__global const VOXEL_T* volume, __global const real2* tf,
                             __global const ushort2* class_lut, __global const VhView* views,
                             const VhSlabLaunch slab, __global real* state_real, __global int* state_int,
                             __global ulong* out_sum, __global ulong* out_count, __global ulong* out_extra) {
    const VhLaunch* launch = &slab.grid;
    const int view = get_global_id(2);
    __global const VhView* v = &views[view];
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const int3 local_dims = (int3)(slab.slab_dims[0], slab.slab_dims[1], slab.slab_dims[2]);
    const real3 shift = (real3)(0, 0, (real)slab.z0);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(v->step, v->step_lo);
    const int bins = launch->bins, entries = launch->entries;
    const float bin_factor = (float)bins, entry_factor = (float)entries;
    const float span = launch->value_span, lo = launch->value_lo, ert = launch->ert;
    const float inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
    const int tf_row = launch->tf_row_kind == VH_TF_PER_VIEW ? min(v->view_index, launch->tf_rows - 1) : 0;
    const real fixed_scale = (real)launch->fixed_scale;
    const real z_lo = slab.first ? -INFINITY : (real)slab.z_lo, z_hi = slab.last ? INFINITY : (real)slab.z_hi;
    __global ulong* sum = out_sum + (size_t)view * bins;
    __global ulong* count = out_count + (size_t)view * bins;
    FOR_EACH_RAY_OF_TILE(a, b, launch->width, launch->height) {
        const real3 start = ray_start(v, a, b);
        int first = 0, last = -1, k0 = 0, k1 = -1;
        if (!clip_ray(start, step, upper, launch->samples, &first, &last)) continue;
        if (!slab_samples(start, step, first, last, z_lo, z_hi, &k0, &k1)) continue;
        const size_t ray = (size_t)view * launch->width * launch->height + (size_t)b * launch->width + a;
        __global real* sr = state_real + ray * VH_SLAB_REALS;
        __global int* si = state_int + ray * VH_SLAB_INTS;
        __global const real2* tf_row_ptr = tf + (size_t)tf_row * entries;
        real transmittance = sr[0];
#if !VH_DOUBLE
        real opacity = sr[1], opacity_carry = sr[2], run_carry = sr[3];
#endif
        real run_sum = sr[4];
        int run_bin = si[0];
        uint run_count = (uint)si[1];
        bool live = si[2] != 0, terminated = si[3] != 0;
        real3 position = start + ((real)k0 + (real)0.5) * step;
        for (int k = k0; k <= k1; ++k, position = start + ((real)k + (real)0.5) * step) {
            const real3 at = position - shift;  /* exact: z0 is an integer below |z| */
#if VH_CLASS_LUT
            const ushort2 value_class = class_lut[(int)volume[nearest_index(at, local_dims)] + VH_LUT_OFFSET];
            const int entry = value_class.x, bin = value_class.y;
#else
            const float rel = sample_field(volume, at, local_dims) - lo;
            const int entry = classify(rel, entry_factor, span, inverse_span, entries - 1);
            const int bin = launch->bin_shift >= 0 ? entry >> launch->bin_shift
                                                   : classify(rel, bin_factor, span, inverse_span, bins - 1);
#endif
            if (bin != run_bin) {
                if (run_bin >= 0) slab_flush(sum, count, run_bin, run_sum, run_count, fixed_scale);
                run_bin = bin;
                run_sum = 0.0;
                run_count = 0;
#if !VH_DOUBLE
                run_carry = 0.0f;
#endif
            }
            ++run_count;
            if (live) {
                if (transmittance < ert) {
                    live = false;
                    terminated = true;
                    continue;
                }
                if (launch->tf_row_kind == VH_TF_PER_SLICE)
                    tf_row_ptr = tf + (size_t)min(k, launch->tf_rows - 1) * entries;
                const real2 alpha = tf_row_ptr[entry];
                const real visibility = transmittance * alpha.x;
#if VH_DOUBLE
                run_sum += visibility;
                transmittance *= alpha.y;
#else
                {
                    const real y = visibility - run_carry, t = run_sum + y;
                    run_carry = (t - run_sum) - y;
                    run_sum = t;
                }
                if (opacity < 0.5f) {
                    const real y = visibility - opacity_carry, t = opacity + y;
                    opacity_carry = (t - opacity) - y;
                    opacity = t;
                    transmittance = 1.0f - opacity;
                } else {
                    transmittance *= alpha.y;
                }
#endif
            }
        }
        if (k1 == last || !slab.carry_runs) {
            /* the ray's last sample, or runs end at every slab (restart mode) */
            if (run_bin >= 0) slab_flush(sum, count, run_bin, run_sum, run_count, fixed_scale);
            run_bin = -1;
            run_sum = 0.0;
            run_count = 0;
#if !VH_DOUBLE
            run_carry = 0.0f;
#endif
        }
        if (k1 == last) {
#if VH_DOUBLE
            const real ray_opacity_real = 1.0 - transmittance;
#else
            const real ray_opacity_real = opacity < 0.5f ? opacity : 1.0f - transmittance;
#endif
            const ulong ray_opacity = (ulong)(ray_opacity_real * fixed_scale + (real)0.5);
            if (ray_opacity) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + VH_EXTRA_OPACITY], ray_opacity);
            if (terminated) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + VH_EXTRA_TERMINATED], 1UL);
        }
        sr[0] = transmittance;
#if !VH_DOUBLE
        sr[1] = opacity;
        sr[2] = opacity_carry;
        sr[3] = run_carry;
#endif
        sr[4] = run_sum;
        si[0] = run_bin;
        si[1] = (int)run_count;
        si[2] = live ? 1 : 0;
        si[3] = terminated ? 1 : 0;
    }
}

/* The two passes' per-ray state on the device (render/slab_visibility.hpp, TwoPassSlabs), so no per-ray work is left
   on the host: slab_state_init sets every ray of `rays` to T = 1 (use_depth = 0) or to T = exp(-tau), opacity
   -expm1(-tau) of its incoming depth image, no open run, live; slab_state_depth writes the depth image of the rays'
   outgoing T (from the opacity the float path tracks while below 1/2). Global size: rays rounded up to the local
   size. The host's optical_depth / depth_transmittance are their CPU reference. */
#define VH_DEPTH_OPAQUE ((ulong)VH_DEPTH_OPAQUE_TAU << VH_DEPTH_FRACTION_BITS)

__kernel void slab_state_init(__global const ulong* depth, const int use_depth, const ulong rays,
                              __global real* state_real, __global int* state_int) {
    const size_t r = get_global_id(0);
    if (r >= rays) return;
    real transmittance = (real)1, opacity = (real)0;
    if (use_depth) {
        const ulong d = depth[r];
        if (d >= VH_DEPTH_OPAQUE) {
            transmittance = (real)0;
            opacity = (real)1;
        } else if (d) {
            const real tau = ldexp((real)d, -VH_DEPTH_FRACTION_BITS);
            transmittance = exp(-tau);
            opacity = -expm1(-tau);
        }
    }
    __global real* sr = state_real + r * VH_SLAB_REALS;
    __global int* si = state_int + r * VH_SLAB_INTS;
    sr[0] = transmittance;
    sr[1] = opacity;
    for (int i = 2; i < VH_SLAB_REALS; ++i) sr[i] = (real)0;
    si[0] = -1; /* no open run */
    si[1] = 0;
    si[2] = 1; /* live */
    si[3] = 0;
}

__kernel void slab_state_depth(__global const real* state_real, const ulong rays, __global ulong* depth) {
    const size_t r = get_global_id(0);
    if (r >= rays) return;
    __global const real* sr = state_real + r * VH_SLAB_REALS;
#if VH_DOUBLE
    const real tau = -log(sr[0]);
#else
    const real tau = sr[1] < 0.5f ? -log1p(-sr[1]) : -log(sr[0]);
#endif
    ulong d = 0;
    if (tau > (real)0) {
        const real fixed = ldexp(tau, VH_DEPTH_FRACTION_BITS);
        d = fixed < (real)VH_DEPTH_OPAQUE ? convert_ulong_rte(fixed) : VH_DEPTH_OPAQUE;
    }
    depth[r] = d;
}

/* Visibility histograms of a volume cut into depth slabs along z (docs/scale-out.md): one launch per slab over the
   slab's voxels (with one ghost layer each side for trilinear sampling). Sample k of a ray belongs to the slab whose
   z range [z_lo, z_hi) holds its position start + (k + 0.5) step, computed with the arithmetic of march_ray
   (visibility.cl), so every sample is counted once and sampled exactly as in the single-volume march. A ray's state
   between slabs lives in `state`: carried whole (T, the open run, compensations, flags: the result then equals the
   single-volume march bit for bit when the slabs run in the order the rays cross them), or restarted from an
   incoming transmittance (two passes: each slab from T = 1, then from the exclusive product of the slabs in front).
   With VH_ADAPTIVE a ray crosses the slab brick by brick over the slab buffer's own min/max brick grid, as the
   adaptive march of visibility.cl crosses the volume (docs/semantics.md, "Adaptive marching"): same histograms. */
#include "vh_types.h"

#include "vh_brick_march.h"
#include "vh_ray_march.h"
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

/* n samples of bin `bin` join the ray's open run, or end it (added to the view's sums) and start the next. */
inline void slab_add_to_run(RayState* s, int bin, uint n, __global ulong* sum, __global ulong* count,
                            real fixed_scale) {
    if (bin != s->run_bin) {
        if (s->run_bin >= 0) slab_flush(sum, count, s->run_bin, s->run_sum, s->run_count, fixed_scale);
        restart_run(s, bin);
    }
    s->run_count += n;
}

/* What one slab launch's rays share. */
typedef struct SlabRays {
    __global const VOXEL_T* volume;
    __global const ushort2* class_lut;
    const VhLaunch* launch;
    __global const real2* tf_row_ptr; /* the view's row (row 0 for per-slice tables, chosen per sample) */
    __global ulong* sum;
    __global ulong* count;
    int3 local_dims; /* the slab buffer's */
    real z0;         /* z of the buffer's first layer: sample positions minus (0, 0, z0) index the buffer, exactly */
    real3 start, step;
    float inverse_span;
    real fixed_scale;
} SlabRays;

/* Position of sample k in the slab buffer's coordinates: exact, z0 being an integer below |z|. */
inline real3 slab_position(const SlabRays* r, int k) {
    return r->start + ((real)k + (real)0.5) * r->step - (real3)(0, 0, r->z0);
}

/* Sample k: classified and counted, composited while the ray is live (early termination before the sample), unless
   its opacity is 0 or the ray is opaque (T == 0): such samples never touch the sums (docs/semantics.md,
   "Accumulation"), and `transparent` says its brick holds only such samples. As march_sample of visibility.cl. */
inline void slab_sample(const SlabRays* r, int k, bool transparent, RayState* s) {
    const int2 classes = sample_classes(r->volume, r->class_lut, r->launch, r->inverse_span, r->local_dims,
                                        slab_position(r, k));
    slab_add_to_run(s, classes.y, 1, r->sum, r->count, r->fixed_scale);
    composite_sample(s, r->launch, r->tf_row_ptr, k, classes.x, transparent);
}

#if VH_ADAPTIVE
/* The brick walk of samples [k0, k1] over the slab buffer's brick grid (3D-DDA of vh_brick_march.h; along z the
   buffer's brick j starts at z0 + j * VH_BRICK): per brick, its first sample index `k`, the next brick's `k_next`,
   and its class code. */
typedef struct BrickWalk {
    int3 nb, j, d;
    int kx, ky, kz, k, k_next, last;
    real3 inverse_step;
} BrickWalk;

inline void brick_walk_start(const SlabRays* r, int k0, int k1, BrickWalk* w) {
    w->nb = brick_counts(r->local_dims);
    w->inverse_step = (real)1 / r->step;
    const real3 c = slab_position(r, k0);
    w->j = (int3)(axis_brick(c.x, w->nb.x), axis_brick(c.y, w->nb.y), axis_brick(c.z, w->nb.z));
    w->d = (int3)(r->step.x > 0 ? 1 : -1, r->step.y > 0 ? 1 : -1, r->step.z > 0 ? 1 : -1);
    w->last = k1;
    w->k = k0;
    w->kx = next_crossing(r->start.x, r->step.x, w->inverse_step.x, w->j.x, w->nb.x, k0, k1);
    w->ky = next_crossing(r->start.y, r->step.y, w->inverse_step.y, w->j.y, w->nb.y, k0, k1);
    w->kz = next_crossing_from(r->start.z, r->step.z, w->inverse_step.z, r->z0, w->j.z, w->nb.z, k0, k1);
    w->k_next = min(min(w->kx, w->ky), w->kz);
}

inline int brick_walk_code(const BrickWalk* w, __global const int* codes) {
    return codes[w->j.x + w->nb.x * (w->j.y + w->nb.y * w->j.z)];
}

/* On to the next brick; false past the last sample. */
inline bool brick_walk_next(const SlabRays* r, BrickWalk* w) {
    const int k = w->k = w->k_next;
    if (k > w->last) return false;
    while (w->kx == k)
        w->kx = next_crossing(r->start.x, r->step.x, w->inverse_step.x, w->j.x += w->d.x, w->nb.x, k, w->last);
    while (w->ky == k)
        w->ky = next_crossing(r->start.y, r->step.y, w->inverse_step.y, w->j.y += w->d.y, w->nb.y, k, w->last);
    while (w->kz == k)
        w->kz = next_crossing_from(r->start.z, r->step.z, w->inverse_step.z, r->z0, w->j.z += w->d.z, w->nb.z, k,
                                   w->last);
    w->k_next = min(min(w->kx, w->ky), w->kz);
    return true;
}

/* Samples [k0, k1] brick by brick, as the adaptive march of visibility.cl: a brick whose samples all fall in one
   bin is counted without sampling where none of them could change the sums (it is clear for the TF, or the ray is
   opaque or terminated); otherwise its samples are marched one by one (not composited in a clear brick). Same
   counts, sums and runs as slab_march_samples, bit for bit. */
inline void slab_march_bricks(const SlabRays* r, int k0, int k1, __global const int* codes, RayState* s) {
    BrickWalk w;
    brick_walk_start(r, k0, k1, &w);
    do {
        const int code = brick_walk_code(&w, codes);
        const bool transparent = code & VH_BRICK_CLEAR;
        const int one_bin = brick_code_bin(code);
        if (one_bin >= 0 && (transparent || !s->live || s->transmittance == (real)0)) {
            if (s->live && s->transmittance < r->launch->ert) { /* the test before the brick's first sample */
                s->live = false;
                s->terminated = true;
            }
            slab_add_to_run(s, one_bin, (uint)(w.k_next - w.k), r->sum, r->count, r->fixed_scale);
        } else {
            s->sampled += (uint)(w.k_next - w.k);
            for (int k = w.k; k < w.k_next; ++k) slab_sample(r, k, transparent, s);
        }
    } while (brick_walk_next(r, &w));
}

/* Pass 1 of the two passes (depth_only): only the ray's outgoing T is read (slab_state_depth), so clear bricks are
   skipped and the ray stops once T = 0 or T < ert; the samples composited are the full march's, in its order, so
   T has its bits. Nothing is counted. */
inline void slab_march_depth(const SlabRays* r, int k0, int k1, __global const int* codes, RayState* s) {
    if (!s->live) return;
    BrickWalk w;
    brick_walk_start(r, k0, k1, &w);
    do {
        if (brick_walk_code(&w, codes) & VH_BRICK_CLEAR) continue;
        for (int k = w.k; k < w.k_next; ++k) {
            if (s->transmittance < r->launch->ert) {
                s->live = false;
                s->terminated = true;
                return;
            }
            if (s->transmittance == (real)0) return;
            ++s->sampled;
            const int2 classes = sample_classes(r->volume, r->class_lut, r->launch, r->inverse_span, r->local_dims,
                                                slab_position(r, k));
            composite_sample(s, r->launch, r->tf_row_ptr, k, classes.x, false);
        }
    } while (brick_walk_next(r, &w));
}
#endif

/* Samples [k0, k1] one by one (the full march). */
inline void slab_march_samples(const SlabRays* r, int k0, int k1, RayState* s) {
    s->sampled += (uint)(k1 - k0 + 1);
    for (int k = k0; k <= k1; ++k) slab_sample(r, k, false, s);
}

/* Global size (W', H', V) as visibility_histogram; `state` holds VH_SLAB_REALS reals and VH_SLAB_INTS ints per ray
   (view-major); out_sum / out_count: V x bins, out_extra: V x VH_EXTRA_COUNT, added to across the slabs' launches.
   brick_codes (read with VH_ADAPTIVE only): per TF row (one union row for per-slice tables) the class code of every
   brick of this slab buffer's grid (brick_class_codes). depth_only (VH_ADAPTIVE): pass 1 of the two passes, which
   needs the outgoing T alone (slab_march_depth). */
__kernel void slab_histogram(__global const VOXEL_T* volume, __global const real2* tf,
                             __global const ushort2* class_lut, __global const VhView* views,
                             const VhSlabLaunch slab, __global real* state_real, __global int* state_int,
                             __global ulong* out_sum, __global ulong* out_count, __global ulong* out_extra,
                             __global const int* brick_codes, const int depth_only) {
    const VhLaunch* launch = &slab.grid;
    const int view = get_global_id(2);
    __global const VhView* v = &views[view];
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const int bins = launch->bins;
    const float span = launch->value_span;
    const int tf_row = launch->tf_row_kind == VH_TF_PER_VIEW ? min(v->view_index, launch->tf_rows - 1) : 0;
    const real z_lo = slab.first ? -INFINITY : (real)slab.z_lo, z_hi = slab.last ? INFINITY : (real)slab.z_hi;
    SlabRays r;
    r.volume = volume;
    r.class_lut = class_lut;
    r.launch = launch;
    r.tf_row_ptr = tf + (size_t)tf_row * launch->entries;
    r.sum = out_sum + (size_t)view * bins;
    r.count = out_count + (size_t)view * bins;
    r.local_dims = (int3)(slab.slab_dims[0], slab.slab_dims[1], slab.slab_dims[2]);
    r.z0 = (real)slab.z0;
    r.step = view_vector(v->step, v->step_lo);
    r.inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
    r.fixed_scale = (real)launch->fixed_scale;
#if VH_ADAPTIVE
    const int3 nb = brick_counts(r.local_dims);
    __global const int* codes = brick_codes + (size_t)tf_row * ((size_t)nb.x * nb.y * nb.z); /* per-slice: union */
#endif
    ulong sampled = 0, composited = 0; /* this work-item's, added once */
    FOR_EACH_RAY_OF_TILE(a, b, launch->width, launch->height) {
        r.start = ray_start(v, a, b);
        int first = 0, last = -1, k0 = 0, k1 = -1;
        if (!clip_ray(r.start, r.step, upper, launch->samples, &first, &last)) continue;
        if (!slab_samples(r.start, r.step, first, last, z_lo, z_hi, &k0, &k1)) continue;
        const size_t ray = (size_t)view * launch->width * launch->height + (size_t)b * launch->width + a;
        __global real* sr = state_real + ray * VH_SLAB_REALS;
        __global int* si = state_int + ray * VH_SLAB_INTS;
        RayState s;
        s.transmittance = sr[0];
#if !VH_DOUBLE
        s.opacity = sr[1];
        s.opacity_carry = sr[2];
        s.run_carry = sr[3];
#endif
        s.run_sum = sr[4];
        s.run_bin = si[0];
        s.run_count = (uint)si[1];
        s.live = si[2] != 0;
        s.terminated = si[3] != 0;
        s.sampled = 0;
        s.composited = 0;
#if VH_ADAPTIVE
        if (depth_only) slab_march_depth(&r, k0, k1, codes, &s);
        else slab_march_bricks(&r, k0, k1, codes, &s);
#else
        slab_march_samples(&r, k0, k1, &s);
#endif
        sampled += s.sampled;
        composited += s.composited;
        if (k1 == last || !slab.carry_runs) {
            /* the ray's last sample, or runs end at every slab (restart mode) */
            if (s.run_bin >= 0) slab_flush(r.sum, r.count, s.run_bin, s.run_sum, s.run_count, r.fixed_scale);
            restart_run(&s, -1);
        }
        if (k1 == last) {
            const ulong ray_opacity = (ulong)(ray_opacity_of(&s) * r.fixed_scale + (real)0.5);
            if (ray_opacity) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + VH_EXTRA_OPACITY], ray_opacity);
            if (s.terminated) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + VH_EXTRA_TERMINATED], 1UL);
        }
        sr[0] = s.transmittance;
#if !VH_DOUBLE
        sr[1] = s.opacity;
        sr[2] = s.opacity_carry;
        sr[3] = s.run_carry;
#endif
        sr[4] = s.run_sum;
        si[0] = s.run_bin;
        si[1] = (int)s.run_count;
        si[2] = s.live ? 1 : 0;
        si[3] = s.terminated ? 1 : 0;
    }
    if (sampled) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + VH_EXTRA_SAMPLED], sampled);
    if (composited) atom_add(&out_extra[(size_t)view * VH_EXTRA_COUNT + VH_EXTRA_COMPOSITED], composited);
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

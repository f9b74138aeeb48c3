/* What a front-to-back march carries along one ray and how a sample joins it (docs/semantics.md, "Accumulation"):
   the ray state, compositing, and a sample's (entry, bin). Shared by visibility.cl and slab_visibility.cl, so the
   single-volume and the slab marches composite and classify with the same arithmetic. */
#ifndef VH_RAY_MARCH_H
#define VH_RAY_MARCH_H

#include "vh_sampling.h"
#include "vh_types.h"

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

/* The ray's open run becomes an empty run of `bin` (the caller flushed the previous one). */
inline void restart_run(RayState* s, int bin) {
    s->run_bin = bin;
    s->run_sum = 0.0;
    s->run_count = 0;
#if !VH_DOUBLE
    s->run_carry = 0.0f;
#endif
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

/* A counted sample of TF entry `entry` at index k joins the compositing: early termination is tested before it
   (T < ert: the ray stops compositing and goes on counting), then it is composited unless its opacity is 0, the ray
   is opaque (T == 0) or its brick is `transparent` (such samples never touch the sums, docs/semantics.md,
   "Accumulation"). `row`: the view's TF row, row 0 for per-slice tables (chosen here by k). */
inline void composite_sample(RayState* s, const VhLaunch* launch, __global const real2* row, int k, int entry,
                             bool transparent) {
    if (!s->live) return;
    if (s->transmittance < launch->ert) {
        s->live = false;
        s->terminated = true;
        return;
    }
    if (transparent || s->transmittance == (real)0) return;
    if (launch->tf_row_kind == VH_TF_PER_SLICE) row += (size_t)min(k, launch->tf_rows - 1) * launch->entries;
    const real2 alpha = row[entry];
    if (alpha.x != (real)0) composite(s, alpha);
}

/* 1 - T of the ray at its end, from the opacity the float path tracks while below 1/2. */
inline real ray_opacity_of(const RayState* s) {
#if VH_DOUBLE
    return 1.0 - s->transmittance;
#else
    return s->opacity < 0.5f ? s->opacity : 1.0f - s->transmittance;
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

/* (entry, bin) of the sample at `position` of a volume of `dims` voxels. */
inline int2 sample_classes(__global const VOXEL_T* volume, __global const ushort2* class_lut, const VhLaunch* launch,
                           float inverse_span, int3 dims, real3 position) {
#if VH_CLASS_LUT
    const ushort2 value_class = class_lut[(int)volume[nearest_index(position, dims)] + VH_LUT_OFFSET];
    return (int2)(value_class.x, value_class.y);
#else
    return value_classes(sample_field(volume, position, dims) - launch->value_lo, launch, inverse_span);
#endif
}

#endif /* VH_RAY_MARCH_H */

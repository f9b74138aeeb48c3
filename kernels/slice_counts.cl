/* Per-slice counts of in-interval samples for the depth heuristic (docs/semantics.md, "Goals"): one work-item per ray of one view;
   n_k = the number of samples at slice index k whose bin lies in [bin_lo, bin_hi]. Sampling, clipping and binning
   come from vh_sampling.h, the same code as visibility.cl, so sum_k n_k equals the visibility kernel's counts
   summed over those bins. */
#include "vh_types.h"
#include "vh_rays.h"
#include "vh_sampling.h"

#ifndef VH_LOCAL_COUNTS
#define VH_LOCAL_COUNTS 1 /* 0: K slices do not fit in local memory; count straight into global memory */
#endif

/* A 1 x 1 tile per work-item, global size (W', H') padded to the work-group size; out_counts holds K ulongs (zeroed
   by the host); local_counts holds K uints when VH_LOCAL_COUNTS. */
__kernel void slice_counts(__global const VOXEL_T* volume, __global const VhView* views, const VhSliceLaunch slice,
                           __global ulong* out_counts, __local uint* local_counts) {
    const VhLaunch launch = slice.grid;
    const int bin_lo = slice.bin_lo, bin_hi = slice.bin_hi;
    const int samples = launch.samples;
#if VH_LOCAL_COUNTS
    const int lid = get_local_id(0) + get_local_size(0) * get_local_id(1);
    const int lsize = get_local_size(0) * get_local_size(1);
    for (int i = lid; i < samples; i += lsize) local_counts[i] = 0;
    barrier(CLK_LOCAL_MEM_FENCE);
#endif
    const int3 dims = (int3)(launch.dims[0], launch.dims[1], launch.dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    __global const VhView* v = &views[0];
    const real3 step = view_vector(v->step, v->step_lo);
    FOR_EACH_RAY_OF_TILE(a, b, launch.width, launch.height) {
        const real3 start = ray_start(v, a, b);
        int first = 0, last = -1;
        if (!clip_ray(start, step, upper, samples, &first, &last)) continue;
        const int bins = launch.bins;
        const float bin_factor = (float)bins, span = launch.value_span, lo = launch.value_lo;
        const float inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
        for (int k = first; k <= last; ++k) {
            const float f = sample_field(volume, start + ((real)k + (real)0.5) * step, dims);
            const int bin = classify(f - lo, bin_factor, span, inverse_span, bins - 1);
            if (bin >= bin_lo && bin <= bin_hi) {
#if VH_LOCAL_COUNTS
                atomic_inc(&local_counts[k]);
#else
                atom_inc(&out_counts[k]);
#endif
            }
        }
    }
#if VH_LOCAL_COUNTS
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int i = lid; i < samples; i += lsize)
        if (local_counts[i]) atom_add(&out_counts[i], (ulong)local_counts[i]);
#endif
}

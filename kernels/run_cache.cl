/* The per-view run cache: each ray's runs of equal (TF entry, bin) class, built once by sampling; population.cl (and
   any other TF-only kernel at a fixed view) then walks the runs instead of the volume. */
#include "vh_types.h"

#include "vh_rays.h"
#include "vh_sampling.h"

/* Class of a sample: the cell of the merged partition of [0,1] by the N entries and the B bins. class_base[e] is the
   first class of entry e and bin_low[e] its first bin, so class = class_base[e] + bin - bin_low[e]. */
inline uint sample_class(float rel, const VhLaunch* launch, float inverse_span, __global const int* class_base,
                         __global const int* bin_low, __global const int* bin_high) {
    const int entry = classify(rel, (float)launch->entries, launch->value_span, inverse_span, launch->entries - 1);
    const int bin = clamp(classify(rel, (float)launch->bins, launch->value_span, inverse_span, launch->bins - 1),
                          bin_low[entry], bin_high[entry]);
    return (uint)(class_base[entry] + bin - bin_low[entry]);
}

/* Marches this work-item's tile of rays. Counting (write == false): per ray, the number of runs into run_total[ray],
   and the TF-independent sample counts per bin into local_count. Writing: the runs themselves, class << 16 | length,
   from run_offset[ray]. */
inline void march_runs(__global const VOXEL_T* volume, __global const VhView* view, const VhLaunch* launch,
                       __global const int* class_base, __global const int* bin_low, __global const int* bin_high,
                       __global const int* class_bin, __global uint* run_total, __global const ulong* run_offset,
                       __global uint* runs, __local uint* local_count, const bool write) {
    const int3 dims = (int3)(launch->dims[0], launch->dims[1], launch->dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(view->step, view->step_lo);
    const float span = launch->value_span, lo = launch->value_lo;
    const float inverse_span = span > 0.0f ? 1.0f / span : 0.0f;
    FOR_EACH_RAY_OF_TILE(a, b, launch->width, launch->height) {
        const int ray = b * launch->width + a;
        const real3 start = ray_start(view, a, b);
        int first = 0, last = -1;
        uint count = 0;
        if (clip_ray(start, step, upper, launch->samples, &first, &last)) {
            __global uint* out = write ? runs + run_offset[ray] : 0;
            uint run_class = 0xffffffffu, run_length = 0;
            for (int k = first; k <= last; ++k) {
                const float rel = sample_field(volume, start + ((real)k + (real)0.5) * step, dims) - lo;
                const uint c = sample_class(rel, launch, inverse_span, class_base, bin_low, bin_high);
                if (c != run_class || run_length == 0xffffu) {
                    if (run_length) {
                        if (write) out[count] = run_class << 16 | run_length;
                        else local_count[class_bin[run_class]] += run_length;
                        ++count;
                    }
                    run_class = c;
                    run_length = 0;
                }
                ++run_length;
            }
            if (run_length) {
                if (write) out[count] = run_class << 16 | run_length;
                else local_count[class_bin[run_class]] += run_length;
                ++count;
            }
        }
        if (!write) run_total[ray] = count;
    }
}

/* Pass 1: runs per ray into run_total and sample counts per bin into out_count (zeroed by the host). One work-item
   per group, a tile of rays each. */
__kernel void count_runs(__global const VOXEL_T* volume, __global const VhView* view, const VhLaunch launch,
                         __global const int* class_base, __global const int* bin_low, __global const int* bin_high,
                         __global const int* class_bin, __global uint* run_total, __global ulong* out_count,
                         __local uint* local_count) {
    const int bins = launch.bins;
    for (int i = 0; i < bins; ++i) local_count[i] = 0;
    march_runs(volume, view, &launch, class_base, bin_low, bin_high, class_bin, run_total, 0, 0, local_count, false);
    for (int i = 0; i < bins; ++i)
        if (local_count[i]) atom_add(&out_count[i], (ulong)local_count[i]);
}

/* Pass 2: the runs of each ray from run_offset[ray] (the prefix sums of pass 1's run_total). */
__kernel void write_runs(__global const VOXEL_T* volume, __global const VhView* view, const VhLaunch launch,
                         __global const int* class_base, __global const int* bin_low, __global const int* bin_high,
                         __global const ulong* run_offset, __global uint* runs) {
    march_runs(volume, view, &launch, class_base, bin_low, bin_high, 0, 0, run_offset, runs, 0, true);
}

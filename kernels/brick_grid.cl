/* The min/max brick grid of a volume (docs/semantics.md, "Adaptive marching"): per brick of VH_BRICK^3 cells the
   smallest and largest voxel value any sample inside the brick can read (its interpolation footprint). */
#include "vh_sampling.h"

#ifndef VH_BRICK
#define VH_BRICK 8
#endif

/* One work-item per brick (bx, by, bz). Brick j of an axis covers the cells [j*VH_BRICK, (j+1)*VH_BRICK) of continuous
   voxel coordinates (the first and last brick extend to the box faces); a trilinear sample there reads the voxels
   j*VH_BRICK .. (j+1)*VH_BRICK (the +1 layer, clamped to the edge), a nearest sample one of the same voxels. Writes
   (min, max) per brick, x fastest. */
__kernel void brick_min_max(__global const VOXEL_T* volume, const int4 dims, const int4 brick_dims,
                            __global float2* out) {
    const int bx = get_global_id(0), by = get_global_id(1), bz = get_global_id(2);
    if (bx >= brick_dims.x || by >= brick_dims.y || bz >= brick_dims.z) return;
    const int3 lo = (int3)(bx, by, bz) * VH_BRICK;
    const int3 hi = min(lo + VH_BRICK, (int3)(dims.x, dims.y, dims.z) - 1);
    float lowest = INFINITY, highest = -INFINITY;
    for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y) {
            const VH_INDEX_T row = (VH_INDEX_T)dims.x * (y + (VH_INDEX_T)dims.y * z);
            for (int x = lo.x; x <= hi.x; ++x) {
                const float v = load_voxel(volume, row + x);
                lowest = fmin(lowest, v);
                highest = fmax(highest, v);
            }
        }
    out[bx + brick_dims.x * (by + brick_dims.y * bz)] = (float2)(lowest, highest);
}

/* The rays of a work-item: where ray (a, b) of a view starts, and the loop over the tile of rays one work-item
   marches. Every kernel that marches the rays of docs/semantics.md, "Geometry", takes both from here. */
#ifndef VH_RAYS_H
#define VH_RAYS_H

#include "vh_sampling.h"

#ifndef VH_TILE_W
#define VH_TILE_W 1 /* rays per work-item along a (set by the host from KernelConfig) */
#endif
#ifndef VH_TILE_H
#define VH_TILE_H 1 /* and along b */
#endif

/* Ray (a, b) starts at origin + a*axis_u + b*axis_v (voxel coordinates; hi + lo pairs in double kernels). */
inline real3 ray_start(__global const VhView* v, int a, int b) {
    return view_vector(v->origin, v->origin_lo) + (real)a * view_vector(v->axis_u, v->axis_u_lo) +
           (real)b * view_vector(v->axis_v, v->axis_v_lo);
}

/* Runs the statement that follows once for each ray (a, b) of this work-item's VH_TILE_W x VH_TILE_H tile that lies
   on the width x height grid, b outer, a inner. `continue` in the statement goes on with the next ray. */
#define FOR_EACH_RAY_OF_TILE(a, b, width, height)                                                               \
    for (int vh_tile_b = 0; vh_tile_b < VH_TILE_H; ++vh_tile_b)                                                 \
        for (int vh_tile_a = 0; vh_tile_a < VH_TILE_W; ++vh_tile_a)                                             \
            for (int a = (int)get_global_id(0) * VH_TILE_W + vh_tile_a, b = (int)get_global_id(1) * VH_TILE_H + \
                                                                            vh_tile_b, vh_tile_once = 1;        \
                 vh_tile_once && a < (width) && b < (height); vh_tile_once = 0)

#endif /* VH_RAYS_H */

/* Host/device structs of the visibility kernels: compiled as C++ (src/cl) and as OpenCL C (the kernels). */
#ifndef VH_TYPES_H
#define VH_TYPES_H

#ifdef __OPENCL_VERSION__
typedef int vh_int;
typedef uint vh_uint;
typedef float vh_float;
#else
#include <cstdint>
typedef std::int32_t vh_int;
typedef std::uint32_t vh_uint;
typedef float vh_float;
#endif

/* One view's rays in continuous voxel coordinates (voxel centres at integers, the box is [-0.5, n-0.5]).
   Ray (a, b) starts at origin + a*axis_u + b*axis_v; its sample k lies at start + (k + 0.5)*step.
   Each vector is a float pair hi + lo (lo = the rounding error of hi), so double kernels get ~48-bit positions
   while the struct needs no fp64 support. */
typedef struct VhView {
    vh_float origin[4];
    vh_float axis_u[4];
    vh_float axis_v[4];
    vh_float step[4];
    vh_float origin_lo[4];
    vh_float axis_u_lo[4];
    vh_float axis_v_lo[4];
    vh_float step_lo[4];
    vh_int view_index; /* selects the row of a per-view TF */
    vh_int pad[3];
} VhView;

/* What every view of one launch shares. */
typedef struct VhLaunch {
    vh_int dims[4];          /* nx, ny, nz, unused */
    vh_float value_lo;       /* value range lo */
    vh_float value_span;     /* hi - lo; 0 means every sample has x = 0 */
    vh_float ert;            /* early termination threshold on T; 0 = off */
    vh_float fixed_scale;    /* 2^s: visibilities are accumulated as round(v * 2^s) in 64-bit integers */
    vh_int width;            /* rays per image side (W = H) */
    vh_int height;
    vh_int samples;          /* K */
    vh_int bins;             /* B */
    vh_int entries;          /* N */
    vh_int tf_rows;          /* rows of the TF table */
    vh_int tf_row_kind;      /* 0 single row, 1 per slice index, 2 per view index */
    vh_int bin_shift;        /* log2(N/B) when N/B is a power of two (bin = entry >> shift), else -1 */
} VhLaunch;

/* render_image (volume_renderer.cl): the ray grid and value range of VhLaunch (dims, value_lo, value_span, width,
   height, samples, entries) and the rendering's own constants. */
typedef struct VhRenderLaunch {
    VhLaunch grid;
    vh_float background[4];  /* r, g, b, unused */
    vh_float inv_spacing[4]; /* 1/(sx, sy, sz), unused */
    vh_float light[4];       /* -d in world coordinates, unused */
    vh_float shading[4];     /* ambient, diffuse, specular, shininess (used when shading_on) */
    vh_int shading_on;
    vh_int alpha_rows;       /* rows of the opacity table: row min(k, rows-1) for slice index k */
    vh_int pad[2];
} VhRenderLaunch;

/* slice_counts (slice_counts.cl): the ray grid of VhLaunch and the bins [bin_lo, bin_hi] a sample must lie in. */
typedef struct VhSliceLaunch {
    VhLaunch grid;
    vh_int bin_lo;
    vh_int bin_hi;
    vh_int pad[2];
} VhSliceLaunch;

/* evaluate_population (population.cl): the run cache's rays, the padded population, the bins. */
typedef struct VhPopulationLaunch {
    vh_int rays;
    vh_int lanes_total;  /* TFs of the launch padded to a multiple of VH_LANES */
    vh_int bins;
    vh_float fixed_scale; /* 2^s, exact in float; the kernel accumulates in double */
} VhPopulationLaunch;

/* evaluate_population_views (population.cl): the number of views, the padded population, the bins. */
typedef struct VhPopulationViewsLaunch {
    vh_int views;
    vh_int lanes_total;
    vh_int bins;
    vh_int unused;
} VhPopulationViewsLaunch;

/* single_tf_pairs and single_tf_walk (single_tf.cl): the run cache's rays, the bins, the distinct (class, length)
   pairs of its runs, the fixed-point scale (2^s, exact in float; the kernels work in double). */
typedef struct VhSingleTfLaunch {
    vh_int rays;
    vh_int bins;
    vh_int pairs;
    vh_float fixed_scale;
} VhSingleTfLaunch;

/* pair_tables, forward_sums and backward_keep (gradient.cl): the rays of one view's run cache, its bins and
   classes, the fixed-point scale of the sums (2^s, exact in float; the kernel works in double), the doubles of T_r
   scratch per work-item of backward_keep (at least the longest ray's runs), the distinct (class, length) pairs of
   its runs and whether pair_tables writes the gradient's step table (1) or the value's factors (0). */
typedef struct VhGradientLaunch {
    vh_int rays;
    vh_int bins;
    vh_int classes;
    vh_float fixed_scale;
    vh_int scratch_stride;
    vh_int pairs;
    vh_int with_step;
} VhGradientLaunch;

#define VH_TF_SINGLE 0
#define VH_TF_PER_SLICE 1
#define VH_TF_PER_VIEW 2

/* Per view, the kernel writes bins visibility sums and bins counts, then these extras. */
#define VH_EXTRA_OPACITY 0    /* sum over rays of 1 - T_final, fixed point */
#define VH_EXTRA_TERMINATED 1 /* rays stopped by early termination */
#define VH_EXTRA_SAMPLED 2    /* samples read from the volume and classified (the rest were counted by brick) */
#define VH_EXTRA_COMPOSITED 3 /* samples that changed the sums (opacity > 0 on a live, not opaque ray) */
#define VH_EXTRA_COUNT 4

#ifndef __OPENCL_VERSION__
#include <cstddef>
static_assert(sizeof(VhView) == 144, "VhView layout must match OpenCL C");
static_assert(offsetof(VhView, step) == 48 && offsetof(VhView, step_lo) == 112 && offsetof(VhView, view_index) == 128,
              "VhView field offsets");
static_assert(sizeof(VhLaunch) == 64, "VhLaunch layout must match OpenCL C");
static_assert(offsetof(VhLaunch, value_lo) == 16 && offsetof(VhLaunch, width) == 32 &&
                  offsetof(VhLaunch, tf_row_kind) == 56,
              "VhLaunch field offsets");
static_assert(sizeof(VhRenderLaunch) == 144 && offsetof(VhRenderLaunch, background) == 64 &&
                  offsetof(VhRenderLaunch, shading_on) == 128,
              "VhRenderLaunch layout must match OpenCL C");
static_assert(sizeof(VhSliceLaunch) == 80 && offsetof(VhSliceLaunch, bin_lo) == 64,
              "VhSliceLaunch layout must match OpenCL C");
static_assert(sizeof(VhPopulationLaunch) == 16 && offsetof(VhPopulationLaunch, fixed_scale) == 12,
              "VhPopulationLaunch layout must match OpenCL C");
static_assert(sizeof(VhPopulationViewsLaunch) == 16 && offsetof(VhPopulationViewsLaunch, bins) == 8,
              "VhPopulationViewsLaunch layout must match OpenCL C");
static_assert(sizeof(VhSingleTfLaunch) == 16 && offsetof(VhSingleTfLaunch, fixed_scale) == 12,
              "VhSingleTfLaunch layout must match OpenCL C");
static_assert(sizeof(VhGradientLaunch) == 28 && offsetof(VhGradientLaunch, fixed_scale) == 12 &&
                  offsetof(VhGradientLaunch, scratch_stride) == 16 && offsetof(VhGradientLaunch, with_step) == 24,
              "VhGradientLaunch layout must match OpenCL C");
#endif

/* slab_histogram (slab_visibility.cl): the whole volume's ray grid in `grid` (dims are the whole volume's), and the
   slab: the dims of its buffer (its voxels plus ghost layers), the z of the buffer's first layer, the sample range
   [z_lo, z_hi) it owns (unbounded below for the first slab, above for the last), whether runs carry over. */
typedef struct VhSlabLaunch {
    VhLaunch grid;
    vh_int slab_dims[4];
    vh_int z0;
    vh_float z_lo;
    vh_float z_hi;
    vh_int first;       /* 1: the slab holding z = 0 (no bound below) */
    vh_int last;        /* 1: the slab holding z = nz - 1 (no bound above) */
    vh_int carry_runs;  /* 1: runs and all ray state carry to the next slab; 0: runs end at the slab (two passes) */
    vh_int pad[2];
} VhSlabLaunch;
#ifndef __OPENCL_VERSION__
static_assert(sizeof(VhSlabLaunch) == 112 && offsetof(VhSlabLaunch, z0) == 80 && offsetof(VhSlabLaunch, carry_runs) == 100,
              "VhSlabLaunch layout must match OpenCL C");
#endif
/* The two passes' depth images (slab_state_init, slab_state_depth): per ray tau = -ln T in fixed point, unit
   2^-VH_DEPTH_FRACTION_BITS, saturated at 1024 (T = 0). */
#define VH_DEPTH_FRACTION_BITS 52
#define VH_DEPTH_OPAQUE_TAU 1024
#endif /* VH_TYPES_H */

/* Emission-absorption volume rendering (docs/semantics.md: sampling, classification, accumulation): one work-item
   composites one pixel's ray front to back, C = sum T_k a_k c_k + T_final * background, with optional Blinn-Phong
   headlight shading from central differences. */
#include "vh_types.h"
#include "vh_rays.h"
#include "vh_sampling.h"

inline float4 float4_of(const float v[4]) { return (float4)(v[0], v[1], v[2], v[3]); }

/* Colour of one ray (a, b). */
inline real3 render_ray(__global const VOXEL_T* volume, __global const float4* color, __global const real2* alpha,
                        __global const VhView* view, const VhRenderLaunch* launch, int a, int b) {
    const int samples = launch->grid.samples, entries = launch->grid.entries;
    const float value_lo = launch->grid.value_lo, value_span = launch->grid.value_span;
    const int alpha_rows = launch->alpha_rows;
    const float4 inv_spacing = float4_of(launch->inv_spacing), light = float4_of(launch->light),
                 shading = float4_of(launch->shading), background = float4_of(launch->background);
    const int3 dims = (int3)(launch->grid.dims[0], launch->grid.dims[1], launch->grid.dims[2]);
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(view->step, view->step_lo);
    const real3 start = ray_start(view, a, b);
    real transmittance = 1.0;
    real3 accumulated = (real3)(0);
    int first = 0, last = -1;
    if (clip_ray(start, step, upper, samples, &first, &last)) {
        const float entry_factor = (float)entries;
        const float inverse_span = value_span > 0.0f ? 1.0f / value_span : 0.0f;
        for (int k = first; k <= last; ++k) {
            const real3 c = start + ((real)k + (real)0.5) * step;
            const float f = sample_field(volume, c, dims);
            const int entry = classify(f - value_lo, entry_factor, value_span, inverse_span, entries - 1);
            const real2 a_pair = alpha[(size_t)min(k, alpha_rows - 1) * entries + entry];
            if (a_pair.x == 0) continue;
            real3 rgb = convert_real3(color[entry].xyz);
            if (launch->shading_on) {
                const float gx = (sample_field(volume, c + (real3)(1, 0, 0), dims) -
                                  sample_field(volume, c - (real3)(1, 0, 0), dims)) * 0.5f * inv_spacing.x;
                const float gy = (sample_field(volume, c + (real3)(0, 1, 0), dims) -
                                  sample_field(volume, c - (real3)(0, 1, 0), dims)) * 0.5f * inv_spacing.y;
                const float gz = (sample_field(volume, c + (real3)(0, 0, 1), dims) -
                                  sample_field(volume, c - (real3)(0, 0, 1), dims)) * 0.5f * inv_spacing.z;
                const real3 g = (real3)(gx, gy, gz);
                const real len = length(g);
                if (len > 0) {
                    const real cosine = fabs(dot(g / len, convert_real3(light.xyz)));
                    const real diffuse = (real)shading.x + (real)shading.y * cosine;
                    const real specular = (real)shading.z * pow(cosine, (real)shading.w);
                    rgb = rgb * diffuse + specular;
                } else {
                    rgb = rgb * ((real)shading.x + (real)shading.y);
                }
            }
            accumulated += (transmittance * a_pair.x) * rgb;
            transmittance *= a_pair.y;
        }
    }
    return accumulated + transmittance * convert_real3(background.xyz);
}

/* launch.grid: dims, value range, width x height rays, K samples, N entries; the rest as VhRenderLaunch says.
   color: N x (r, g, b, unused); alpha: alpha_rows x N x (corrected alpha, 1 - corrected alpha), row min(k, rows-1)
   for slice index k. A 1 x 1 tile per work-item; the global size is padded to the work-group size.
   out: height x width x RGB floats, row 0 at the top (+v up). */
__kernel void render_image(__global const VOXEL_T* volume, __global const float4* color, __global const real2* alpha,
                           __global const VhView* view, const VhRenderLaunch launch, __global float* out) {
    const int width = launch.grid.width, height = launch.grid.height;
    FOR_EACH_RAY_OF_TILE(a, b, width, height) {
        const real3 accumulated = render_ray(volume, color, alpha, view, &launch, a, b);
        const size_t pixel = ((size_t)(height - 1 - b) * width + a) * 3;
        out[pixel] = (float)accumulated.x;
        out[pixel + 1] = (float)accumulated.y;
        out[pixel + 2] = (float)accumulated.z;
    }
}

/* Emission-absorption volume rendering (SPEC §1-3 sampling): one work-item composites one pixel's ray front to back,
   C = sum T_k a_k c_k + T_final * background, with optional Blinn-Phong headlight shading from central differences. */
#include "vh_types.h"
#include "vh_sampling.h"

/* grid = (width, height, samples K, entries N); dims.w unused; inv_spacing = 1/(sx, sy, sz);
   light = -d in world coordinates; shading = (ambient, diffuse, specular, shininess), used when shading_on.
   color: N x (r, g, b, unused); alpha: alpha_rows x N x (corrected alpha, 1 - corrected alpha), row min(k, rows-1)
   for slice index k.
   out: height x width x RGB floats, row 0 at the top (+v up). */
__kernel void render_image(__global const VOXEL_T* volume, __global const float4* color, __global const real2* alpha,
                           __global const VhView* view, const int4 dims4, const float value_lo, const float value_span,
                           const int4 grid, const float4 background, const float4 inv_spacing, const float4 light,
                           const float4 shading, const int shading_on, const int alpha_rows, __global float* out) {
    const int a = get_global_id(0), b = get_global_id(1);
    const int width = grid.x, height = grid.y, samples = grid.z, entries = grid.w;
    if (a >= width || b >= height) return;
    const int3 dims = dims4.xyz;
    const real3 upper = convert_real3(dims) - (real)0.5;
    const real3 step = view_vector(view->step, view->step_lo);
    const real3 start = view_vector(view->origin, view->origin_lo) + (real)a * view_vector(view->axis_u, view->axis_u_lo) +
                        (real)b * view_vector(view->axis_v, view->axis_v_lo);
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
            if (shading_on) {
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
    accumulated += transmittance * convert_real3(background.xyz);
    const size_t pixel = ((size_t)(height - 1 - b) * width + a) * 3;
    out[pixel] = (float)accumulated.x;
    out[pixel + 1] = (float)accumulated.y;
    out[pixel + 2] = (float)accumulated.z;
}

/* The plain C baseline ../shared/peers/cref.c as bench_cref calls it (bench/cref_adapter.c). */
#ifndef VISHIST_CREF_ADAPTER_H
#define VISHIST_CREF_ADAPTER_H
#ifdef __cplusplus
extern "C" {
#endif

/* cref.c's march over an edge^3 volume (uint8 when !wide, else uint16), a width x width ray grid of `samples` samples
   per ray: sample s of ray (px, py) at origin + px*du + py*dv + s*d (cref.c's View). tf: 256 opacities.
   hist, counts: 256 bins each, added to. Returns cref.c's own samples per second. */
double cref_march(int wide, int trilinear, const void* voxels, int edge, int width, int samples, const float origin[3],
                  const float du[3], const float dv[3], const float d[3], const float* tf, long long* hist,
                  long long* counts);

#ifdef __cplusplus
}
#endif
#endif

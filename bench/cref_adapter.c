/* Compiles the plain C baseline ../shared/peers/cref.c as it is (its main renamed), with its own flags
   (-O3 -march=native -fopenmp, bench/CMakeLists.txt), and exposes its march functions to bench_cref. */
#define main cref_main
#include CREF_SOURCE
#undef main
#include "cref_adapter.h"

double cref_march(int wide, int trilinear, const void* voxels, int edge, int width, int samples_per_ray,
                  const float origin[3], const float du[3], const float dv[3], const float d[3], const float* tf,
                  long long* hist, long long* counts) {
  n = edge;
  W = width;
  NS = samples_per_ray;
  View v;
  for (int i = 0; i < 3; i++) {
    v.o[i] = origin[i];
    v.du[i] = du[i];
    v.dv[i] = dv[i];
    v.d[i] = d[i];
  }
  if (wide) return trilinear ? march_u16_tri(voxels, tf, &v, hist, counts) : march_u16_nn(voxels, tf, &v, hist, counts);
  return trilinear ? march_u8_tri(voxels, tf, &v, hist, counts) : march_u8_nn(voxels, tf, &v, hist, counts);
}

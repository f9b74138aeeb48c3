// Fixtures shared by the bench programs: one OpenCL runtime per program, the engine volume, the bench TF.
#pragma once

#include "cl/cl_runtime.hpp"
#include "core/tf_table.hpp"
#include "core/volume.hpp"

namespace vh::bench {

// The runtime every benchmark of one program shares (Google Benchmark calls free functions, so the program owns one
// runtime, made on first use, for its whole run).
ClRuntime& runtime();
// engine (uint8) from the shared data as loaded, or its voxels widened to uint16 (v * 257) for the 16-bit case.
const Volume& engine_volume(VoxelType type = VoxelType::UInt8);
// The bench TF of `entries` entries: air (x < 0.1) clear, then a faint ramp with a Gaussian bump at x = 0.7.
TfTable bench_tf(int entries);

}  // namespace vh::bench

// The exact rounding of sample positions, nearest-voxel choice and bin/entry classification that every double
// kernel follows (docs/semantics.md, "Exact rounding"); the CPU reference follows it too, so counts agree exactly.
#pragma once
#include <array>
#include <cstdint>

#include "core/volume.hpp"
#include "render/view_geometry.hpp"

namespace vh {

// A ray grid in continuous voxel coordinates as the kernels receive it: each vector is the double value of the
// VhView float pair hi + lo (48-bit), so host and device start from the same numbers.
struct SampleGrid {
    std::array<double, 3> origin{}, axis_u{}, axis_v{}, step{};
    std::array<double, 3> upper{};  // n - 1/2 per axis: the box is [-1/2, n - 1/2], closed

    explicit SampleGrid(const ViewGeometry& geometry, const Volume& volume);
    // Sample k of ray (a, b): start = (origin + a*axis_u) + b*axis_v, then start + (k + 1/2)*step, each operation
    // rounded to double (no fused multiply-add: the kernels say #pragma OPENCL FP_CONTRACT OFF).
    std::array<double, 3> position(int a, int b, int k) const;
    // -1/2 <= c <= n - 1/2 on every axis (a sample on a face is inside).
    bool inside(const std::array<double, 3>& c) const;
};

// Nearest voxel of position c: floor(c + 1/2) in double (ties go up), clamped to [0, n-1].
std::array<std::int64_t, 3> nearest_voxel(const std::array<double, 3>& c, const std::array<std::int64_t, 3>& dims);

// Bin or entry of a sample value: with lo_f = float(lo), span_f = float(hi - lo) and rel = float(float(f) - lo_f),
// the cell is trunc(double(rel) * cells / double(span_f)) clamped to [0, cells - 1] (0 when span_f is 0). For
// integer data with |values| < 2^24 every step is exact, so this is floor((f - lo) * cells / (hi - lo)) of one
// correctly rounded division.
struct ValueClassifier {
    float lo_f = 0.0f, span_f = 0.0f;
    ValueClassifier(double lo, double hi) : lo_f(static_cast<float>(lo)), span_f(static_cast<float>(hi - lo)) {}
    int cell(double value, int cells) const;
};

}  // namespace vh

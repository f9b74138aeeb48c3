// The kernels' view of a ray grid (VhView, the double-precision geometry in continuous voxel coordinates) and the
// launch constants every ray-marching kernel shares (VhLaunch).
#pragma once
#include <utility>

#include "core/histogram_types.hpp"
#include "core/volume.hpp"
#include "render/view_geometry.hpp"
#include "vh_types.h"

namespace vh {

// Ray (a, b) of `geometry` starts at origin + a*axis_u + b*axis_v in voxel coordinates (centres at integers), each
// vector a float hi + lo pair. Every kernel that marches the rays takes its view from here.
VhView kernel_view(const ViewGeometry& geometry, const Volume& volume, int view_index);

// Dims, value range [lo, hi], ray grid, bins and entries of a launch with `settings` on `geometry`; accumulators
// scaled by `fixed_scale`; one TF row (callers with 2D tables set tf_rows and tf_row_kind).
VhLaunch sampling_launch(const Volume& volume, const ViewGeometry& geometry, const HistogramSettings& settings,
                         std::pair<double, double> range, double fixed_scale);

// The fraction bits of the fixed-point accumulators for this grid: a view's total visibility is at most its number
// of rays, so the sum stays below 2^62; at most `max_bits`.
int fixed_bits_for(const ViewGeometry& geometry, int max_bits);

// `value` rounded up to a multiple of `multiple` (global NDRange sizes).
inline int round_up(int value, int multiple) { return (value + multiple - 1) / multiple * multiple; }

}  // namespace vh

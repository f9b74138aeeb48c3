// The kernels' view of a ray grid (VhView): the double-precision geometry in continuous voxel coordinates.
#pragma once
#include "io/volume.hpp"
#include "render/view_geometry.hpp"
#include "vh_types.h"

namespace vh {

// Ray (a, b) of `geometry` starts at origin + a*axis_u + b*axis_v in voxel coordinates (centres at integers), each
// vector a float hi + lo pair. Every kernel that marches the SPEC §2 rays takes its view from here.
VhView kernel_view(const ViewGeometry& geometry, const Volume& volume, int view_index);

// `value` rounded up to a multiple of `multiple` (global NDRange sizes).
inline int round_up(int value, int multiple) { return (value + multiple - 1) / multiple * multiple; }

}  // namespace vh

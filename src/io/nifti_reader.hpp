// NIfTI reader: NIfTI-1 and NIfTI-2 (.nii, .nii.gz), .hdr/.img pairs (NIfTI 'ni1'/'ni2' and Analyze 7.5),
// 3D volumes or one volume of a 4D file, every integer/float datatype (converted as stored_type.hpp states).
#pragma once
#include <string>

#include "core/volume.hpp"
#include "io/read_options.hpp"

namespace vh {

// Reads a NIfTI/Analyze file (see docs/formats-volumes.md); `options.volume_index` picks the volume of a 4D file.
// Throws InputError naming `path`.
Volume read_nifti(const std::string& path, const ReadOptions& options = {});

// True when the bytes hold a NIfTI-1/-2 header (sizeof_hdr 348 or 540 in either byte order).
bool looks_like_nifti(const std::string& prefix);

}  // namespace vh

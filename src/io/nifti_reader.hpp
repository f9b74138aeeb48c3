// NIfTI-1 reader: single-file .nii and gzip-compressed .nii.gz, 3D scalar volumes, optional scl_slope/scl_inter.
#pragma once
#include <string>

#include "core/volume.hpp"

namespace vh {

// Reads a NIfTI-1 file (see docs/formats-volumes.md); throws InputError naming `path`.
Volume read_nifti(const std::string& path);

}  // namespace vh

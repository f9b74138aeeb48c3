// DICOM reader: a folder (or one file of it) holding one image series becomes one volume, through GDCM.
#pragma once
#include <string>

#include "io/read_options.hpp"
#include "core/volume.hpp"

namespace vh {

// True when `path` is a folder or a file with the DICOM preamble ("DICM" at byte 128).
bool looks_like_dicom(const std::string& path);

// Reads the series that `path` (a folder, or one file of the series) belongs to. Slices are sorted by Image
// Position (Patient) along the slice normal; spacing comes from Pixel Spacing and the slice positions; Rescale
// Slope/Intercept are applied. Uneven gaps, gantry tilt, mixed orientations or sizes are refused (not resampled).
// A folder of several series needs `options.series_uid`; the error lists them. Throws InputError naming the path.
Volume read_dicom(const std::string& path, const ReadOptions& options);

}  // namespace vh

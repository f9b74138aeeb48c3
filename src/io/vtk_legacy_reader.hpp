// Legacy VTK (.vtk) STRUCTURED_POINTS reader: ASCII or BINARY (big-endian) scalar point/cell data.
#pragma once
#include <string>

#include "io/read_options.hpp"
#include "core/volume.hpp"

namespace vh {

// True when the file starts with "# vtk DataFile".
bool looks_like_vtk_legacy(const std::string& prefix);

// Reads the SCALARS attribute named `options.array_name`, else the first one. Spacing from SPACING (or
// ASPECT_RATIO). Throws InputError naming the file.
Volume read_vtk_legacy(const std::string& path, const ReadOptions& options);

}  // namespace vh

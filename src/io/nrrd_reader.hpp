// NRRD reader: attached (.nrrd) and detached (.nhdr) headers, raw and gzip encodings, 3D scalar volumes.
#pragma once
#include <string>

#include "core/volume.hpp"

namespace vh {

// Reads a NRRD file (see docs/formats-volumes.md); throws InputError naming `path` (and the data file).
Volume read_nrrd(const std::string& path);

}  // namespace vh

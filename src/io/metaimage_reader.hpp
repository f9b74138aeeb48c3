// MetaImage reader: .mhd (header + separate data file) and .mha (data after the header), raw or zlib-compressed.
#pragma once
#include <string>

#include "core/volume.hpp"

namespace vh {

// Reads a MetaImage file (see docs/formats-volumes.md); throws InputError naming `path` (and the data file).
Volume read_metaimage(const std::string& path);

}  // namespace vh

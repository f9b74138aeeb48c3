// VTK XML ImageData (.vti) reader: ascii, base64 binary, appended raw/base64, zlib-compressed arrays, via pugixml.
#pragma once
#include <string>

#include "io/read_options.hpp"
#include "core/volume.hpp"

namespace vh {

// Reads one single-component array (point or cell data) of a .vti file: `options.array_name`, else the active
// Scalars, else the only array. Spacing from the Spacing attribute. Throws InputError naming the file.
Volume read_vti(const std::string& path, const ReadOptions& options);

}  // namespace vh

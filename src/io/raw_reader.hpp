// Headerless raw volume reader: the layout (dims, type, spacing, endianness, byte skip) comes from the caller.
#pragma once
#include <string>

#include "core/volume.hpp"
#include "io/volume_reader.hpp"

namespace vh {

// Reads `path` as raw voxels laid out by `layout`; the file must hold exactly byte_skip + the voxel bytes.
Volume read_raw(const std::string& path, const RawLayout& layout);

}  // namespace vh

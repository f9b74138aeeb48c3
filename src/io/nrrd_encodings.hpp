// NRRD data encodings beyond raw and gzip: bzip2 (libbz2), ascii and hex, called from the NRRD reader.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/reader_util.hpp"
#include "io/stored_type.hpp"
#include "core/voxel_buffer.hpp"

namespace vh::io_detail {

// True for "bzip2"/"bz2", "ascii"/"txt"/"text", "hex".
bool is_extra_nrrd_encoding(const std::string& encoding);

// The `count` elements of `type` held from byte `start` of `data` in `encoding`, after `byte_skip` decoded bytes
// (bzip2 only). Returns bytes in the file's byte order for bzip2 and hex; ascii values come back in host order
// (`host_order` is set). Fails (naming the file) on truncated, corrupt or extra data.
VoxelBytes read_nrrd_encoded(const Source& data, std::uint64_t start, const std::string& encoding,
                                         std::uint64_t byte_skip, StoredType type, std::uint64_t count,
                                         bool& host_order);

}  // namespace vh::io_detail

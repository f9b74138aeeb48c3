// Shared plumbing of the volume readers: error context, checked sizes, bounded file reads and text parsing.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/gzip.hpp"
#include "core/volume.hpp"
#include "core/voxel_buffer.hpp"

namespace vh::io_detail {

// The file being read and how to name it: messages start with `owner` (the path the user gave);
// when `file` is another file (a detached data file) the message names it too.
struct Source {
    std::string owner;
    std::string file;

    Source(std::string owner_path, std::string file_path) : owner(std::move(owner_path)), file(std::move(file_path)) {}
    explicit Source(const std::string& path) : owner(path), file(path) {}
    [[noreturn]] void fail(const std::string& problem) const;
    Inflater::FailFn fail_fn() const;
};

// Size of the file in bytes; fails if it is missing, unreadable or not a regular file.
std::uint64_t file_size(const Source& src);
// The file opened for reading (fails with the reason when it cannot be).
std::ifstream open_input(const Source& src);
// An Inflater input that reads from `in` (which must outlive the Inflater).
Inflater::ReadFn stream_reader(std::istream& in);
// Exactly `n` bytes from `offset`; fails if the file is shorter.
VoxelBytes read_bytes(const Source& src, std::uint64_t offset, std::uint64_t n);
// Up to `max` bytes from the start of the file.
std::string read_prefix(const Source& src, std::size_t max);

// dims product * voxel size, with every dim positive, no uint64 overflow and at most kMaxVolumeBytes.
std::uint64_t payload_bytes(const Source& src, const std::array<std::int64_t, 3>& dims, VoxelType type);

// Uncompressed voxel data: `expected` bytes starting at `offset`, or the file's last `expected` bytes when
// `at_end`. The data region (file size - offset) must hold exactly `expected` bytes: less is "truncated",
// more is a size mismatch ("file holds N data bytes, header says M").
VoxelBytes read_raw_payload(const Source& src, std::uint64_t offset, bool at_end, std::uint64_t expected);

// Compressed voxel data: the rest of the file from `offset` (or `compressed_size` bytes if given) is one
// gzip/zlib stream; `skip` decompressed bytes are dropped, then exactly `expected` bytes are kept and the
// stream must end there.
VoxelBytes read_compressed_payload(const Source& src, std::uint64_t offset,
                                               std::optional<std::uint64_t> compressed_size, Inflater::Format format,
                                               std::uint64_t skip, std::uint64_t expected);

// Byte order conversion and the final checks; sets path, dims, spacing, type and data.
Volume make_volume(const std::string& path, const std::array<std::int64_t, 3>& dims,
                   const std::array<double, 3>& spacing, VoxelType type, VoxelBytes data,
                   bool stored_big_endian);

// Text helpers.
std::string trim(std::string_view s);
std::string lower(std::string_view s);
std::vector<std::string> split_ws(std::string_view s);
std::optional<std::int64_t> parse_int(std::string_view s);
std::optional<double> parse_double(std::string_view s);
// Resolves a data file name relative to the directory of `header_path` (absolute names stay as they are).
std::string resolve_relative(const std::string& header_path, const std::string& name);
// The header's lines up to (not including) the first empty line; `data_offset` receives the byte offset just
// after that empty line (or the prefix length when there is none, with `terminated` false).
std::vector<std::string> header_lines(const std::string& prefix, std::size_t& data_offset, bool& terminated);

}  // namespace vh::io_detail

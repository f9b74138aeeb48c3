// Stored voxel types of the field's formats (wider than VoxelType) and their conversion to a type the engine holds.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/volume.hpp"
#include "core/voxel_buffer.hpp"

namespace vh::io_detail {

// Every scalar type a reader may meet in a file. The engine holds only uint8, uint16, int16 and float32
// (VoxelType); `convert_stored` maps the rest as docs/formats.md states.
enum class StoredType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

std::size_t stored_size(StoredType type);
std::string to_string(StoredType type);
bool is_integer(StoredType type);
// The stored type of a supported VoxelType.
StoredType stored_of(VoxelType type);

// Scaling applied to stored values: value = slope * stored + intercept.
struct Rescale {
    double slope = 1.0;
    double intercept = 0.0;
    bool identity() const { return slope == 1.0 && intercept == 0.0; }
};

// Result type rules (one place):
// - uint8, uint16, int16, float32 without scaling are kept.
// - Any other integer type (int8, int32, uint32, int64, uint64), and integer data with a scaling whose results are
//   all whole numbers, become the narrowest of uint8/int16/uint16 that holds every value exactly, else float32
//   (a warning when a value's magnitude exceeds 2^24, where float32 is no longer exact).
// - float64, or a scaling with fractional results, becomes float32; a value beyond float32's range is an error.
// `scaled_to_float` forces float32 whenever the scaling is not the identity (NIfTI's historical rule).
struct Converted {
    VoxelType type = VoxelType::UInt8;
    VoxelBytes data;    // host order
    std::string note;               // "" when the stored type was kept, else what was done
    std::vector<std::string> warnings;
};

// `bytes` holds `count` elements of `stored` in the given byte order; `fail` throws (names the file).
Converted convert_stored(VoxelBytes bytes, std::size_t count, StoredType stored, bool big_endian,
                         const Rescale& rescale, bool scaled_to_float,
                         const std::function<void(const std::string&)>& fail);

// A validated Volume from converted data; the conversion's note and warnings go to details/warnings.
Volume make_converted_volume(const std::string& path, const std::array<std::int64_t, 3>& dims,
                             const std::array<double, 3>& spacing, Converted converted);

// Writes `value` as one host-order element of `type` at `out` (text formats: ascii NRRD/VTK); false when it does
// not fit the type (out of range, or a fraction for an integer type).
bool encode_element(double value, StoredType type, std::byte* out);

// Parses the stored-type spellings of NRRD, VTK and MetaImage ("int", "unsigned int", "double", "int8", ...).
std::optional<StoredType> parse_stored_type(const std::string& name);

}  // namespace vh::io_detail

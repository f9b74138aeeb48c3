// Conversion of stored voxel types to the engine's types (see stored_type.hpp for the rules).
#include "io/stored_type.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "io/byte_order.hpp"
#include "io/reader_util.hpp"

namespace vh::io_detail {

std::size_t stored_size(StoredType t) {
    switch (t) {
        case StoredType::Int8: case StoredType::UInt8: return 1;
        case StoredType::Int16: case StoredType::UInt16: return 2;
        case StoredType::Int32: case StoredType::UInt32: case StoredType::Float32: return 4;
        case StoredType::Int64: case StoredType::UInt64: case StoredType::Float64: return 8;
    }
    return 0;
}

std::string to_string(StoredType t) {
    switch (t) {
        case StoredType::Int8: return "int8";
        case StoredType::UInt8: return "uint8";
        case StoredType::Int16: return "int16";
        case StoredType::UInt16: return "uint16";
        case StoredType::Int32: return "int32";
        case StoredType::UInt32: return "uint32";
        case StoredType::Int64: return "int64";
        case StoredType::UInt64: return "uint64";
        case StoredType::Float32: return "float32";
        case StoredType::Float64: return "float64";
    }
    return "?";
}

bool is_integer(StoredType t) { return t != StoredType::Float32 && t != StoredType::Float64; }

StoredType stored_of(VoxelType t) {
    switch (t) {
        case VoxelType::UInt8: return StoredType::UInt8;
        case VoxelType::UInt16: return StoredType::UInt16;
        case VoxelType::Int16: return StoredType::Int16;
        case VoxelType::Float32: return StoredType::Float32;
    }
    return StoredType::UInt8;
}

std::optional<StoredType> parse_stored_type(const std::string& raw) {
    const std::string n = lower(trim(raw));
    if (n == "int8" || n == "signed char" || n == "int8_t" || n == "char" || n == "met_char") return StoredType::Int8;
    if (n == "uint8" || n == "uchar" || n == "unsigned char" || n == "uint8_t" || n == "met_uchar" ||
        n == "unsigned_char")
        return StoredType::UInt8;
    if (n == "int16" || n == "short" || n == "short int" || n == "signed short" || n == "signed short int" ||
        n == "int16_t" || n == "met_short")
        return StoredType::Int16;
    if (n == "uint16" || n == "ushort" || n == "unsigned short" || n == "unsigned short int" || n == "uint16_t" ||
        n == "met_ushort" || n == "unsigned_short")
        return StoredType::UInt16;
    if (n == "int32" || n == "int" || n == "signed int" || n == "int32_t" || n == "met_int") return StoredType::Int32;
    if (n == "uint32" || n == "uint" || n == "unsigned int" || n == "uint32_t" || n == "met_uint" ||
        n == "unsigned_int")
        return StoredType::UInt32;
    if (n == "int64" || n == "longlong" || n == "long long" || n == "long long int" || n == "signed long long" ||
        n == "signed long long int" || n == "int64_t" || n == "met_long_long" || n == "vtktypeint64")
        return StoredType::Int64;
    if (n == "uint64" || n == "ulonglong" || n == "unsigned long long" || n == "unsigned long long int" ||
        n == "uint64_t" || n == "met_ulong_long" || n == "vtktypeuint64")
        return StoredType::UInt64;
    if (n == "float32" || n == "float" || n == "met_float") return StoredType::Float32;
    if (n == "float64" || n == "double" || n == "met_double") return StoredType::Float64;
    return std::nullopt;
}

namespace {

template <typename T>
double load(const std::byte* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return static_cast<double>(v);
}

double element(const std::byte* p, StoredType t) {
    switch (t) {
        case StoredType::Int8: return load<std::int8_t>(p);
        case StoredType::UInt8: return load<std::uint8_t>(p);
        case StoredType::Int16: return load<std::int16_t>(p);
        case StoredType::UInt16: return load<std::uint16_t>(p);
        case StoredType::Int32: return load<std::int32_t>(p);
        case StoredType::UInt32: return load<std::uint32_t>(p);
        case StoredType::Int64: return load<std::int64_t>(p);
        case StoredType::UInt64: return load<std::uint64_t>(p);
        case StoredType::Float32: return load<float>(p);
        case StoredType::Float64: return load<double>(p);
    }
    return 0.0;
}

// Rewrites the `count` stored elements of `bytes` as T in the same buffer, so that a conversion never holds a
// second copy of the volume (docs/reliability.md, memory). Growing types run from the last voxel down, shrinking
// ones from the first up: either way every write lands on bytes whose voxel has already been read.
template <typename T>
void store_all_in_place(VoxelBytes& bytes, std::size_t count, StoredType stored, const Rescale& rescale) {
    const std::size_t size = stored_size(stored);
    auto convert = [&](std::size_t i) {
        double v = element(bytes.data() + i * size, stored);
        if (!rescale.identity()) v = rescale.slope * v + rescale.intercept;
        const T x = static_cast<T>(v);
        std::memcpy(bytes.data() + i * sizeof(T), &x, sizeof(T));
    };
    if (sizeof(T) >= size) {
        bytes.resize(count * sizeof(T));
        for (std::size_t i = count; i-- > 0;) convert(i);
    } else {
        for (std::size_t i = 0; i < count; ++i) convert(i);
        bytes.resize(count * sizeof(T));
        bytes.shrink_to_fit();
    }
}

std::string number_text(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

}  // namespace

Converted convert_stored(VoxelBytes bytes, std::size_t count, StoredType stored, bool big_endian,
                         const Rescale& rescale, bool scaled_to_float,
                         const std::function<void(const std::string&)>& fail) {
    const std::size_t size = stored_size(stored);
    if (bytes.size() != count * size)
        fail("holds " + std::to_string(bytes.size()) + " voxel bytes, expected " + std::to_string(count * size));
    to_host_order(bytes.data(), bytes.size(), size, big_endian);
    if (!std::isfinite(rescale.slope) || !std::isfinite(rescale.intercept))
        fail("the value scaling (slope " + number_text(rescale.slope) + ", intercept " +
             number_text(rescale.intercept) + ") is not finite");

    Converted out;
    const bool kept_type = stored == StoredType::UInt8 || stored == StoredType::UInt16 ||
                           stored == StoredType::Int16 || stored == StoredType::Float32;
    if (kept_type && rescale.identity()) {
        out.type = stored == StoredType::UInt8    ? VoxelType::UInt8
                   : stored == StoredType::UInt16 ? VoxelType::UInt16
                   : stored == StoredType::Int16  ? VoxelType::Int16
                                                  : VoxelType::Float32;
        out.data = std::move(bytes);
        return out;
    }

    // Pass 1: the range and whether every value is whole; pass 2 (store_all_in_place) converts in the same buffer.
    auto value_at = [&](std::size_t i) {
        const double v = element(bytes.data() + i * size, stored);
        return rescale.identity() ? v : rescale.slope * v + rescale.intercept;
    };
    bool whole = is_integer(stored) && !(scaled_to_float && !rescale.identity());
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < count; ++i) {
        const double v = value_at(i);
        if (whole && v != std::floor(v)) whole = false;
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    const std::string scaling = rescale.identity()
                                    ? std::string()
                                    : " after scaling (slope " + number_text(rescale.slope) + ", intercept " +
                                          number_text(rescale.intercept) + ")";
    if (count == 0) lo = hi = 0;
    if (whole) {
        if (lo >= 0 && hi <= 255) {
            out.type = VoxelType::UInt8;
            store_all_in_place<std::uint8_t>(bytes, count, stored, rescale);
            out.data = std::move(bytes);
        } else if (lo >= -32768 && hi <= 32767) {
            out.type = VoxelType::Int16;
            store_all_in_place<std::int16_t>(bytes, count, stored, rescale);
            out.data = std::move(bytes);
        } else if (lo >= 0 && hi <= 65535) {
            out.type = VoxelType::UInt16;
            store_all_in_place<std::uint16_t>(bytes, count, stored, rescale);
            out.data = std::move(bytes);
        }
        if (!out.data.empty() || count == 0) {
            if (count == 0) out.type = VoxelType::Int16;
            out.note = "stored " + to_string(stored) + scaling + ", held as " + vh::to_string(out.type) +
                       " (every value " + number_text(lo) + " .. " + number_text(hi) + " fits exactly)";
            return out;
        }
    }
    // float32: range checked; integers beyond 2^24 are rounded (warned).
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    for (std::size_t i = 0; i < count; ++i) {
        const double v = value_at(i);
        if (std::isfinite(v) && std::fabs(v) > kFloatMax)
            fail("voxel " + std::to_string(i) + " is " + number_text(v) + scaling +
                 ", beyond the float32 range the engine holds (it would be infinite)");
    }
    out.type = VoxelType::Float32;
    store_all_in_place<float>(bytes, count, stored, rescale);
    out.data = std::move(bytes);
    out.note = "stored " + to_string(stored) + scaling + ", held as float32 (range " + number_text(lo) + " .. " +
               number_text(hi) + ")";
    if (is_integer(stored) && std::max(std::fabs(lo), std::fabs(hi)) > 16777216.0)
        out.warnings.push_back("values up to " + number_text(std::max(std::fabs(lo), std::fabs(hi))) +
                               " exceed 2^24: held as float32 they are rounded");
    return out;
}

namespace {
template <typename T>
bool encode_as(double v, std::byte* out) {
    if constexpr (std::is_integral_v<T>) {
        if (v != std::floor(v) || v < static_cast<double>(std::numeric_limits<T>::lowest()) ||
            v > static_cast<double>(std::numeric_limits<T>::max()))
            return false;
    } else if constexpr (sizeof(T) == 4) {
        if (std::isfinite(v) && std::fabs(v) > std::numeric_limits<float>::max()) return false;
    }
    const T x = static_cast<T>(v);
    std::memcpy(out, &x, sizeof(T));
    return true;
}
}  // namespace

bool encode_element(double v, StoredType t, std::byte* out) {
    switch (t) {
        case StoredType::Int8: return encode_as<std::int8_t>(v, out);
        case StoredType::UInt8: return encode_as<std::uint8_t>(v, out);
        case StoredType::Int16: return encode_as<std::int16_t>(v, out);
        case StoredType::UInt16: return encode_as<std::uint16_t>(v, out);
        case StoredType::Int32: return encode_as<std::int32_t>(v, out);
        case StoredType::UInt32: return encode_as<std::uint32_t>(v, out);
        case StoredType::Int64: return encode_as<std::int64_t>(v, out);
        case StoredType::UInt64: return encode_as<std::uint64_t>(v, out);
        case StoredType::Float32: return encode_as<float>(v, out);
        case StoredType::Float64: return encode_as<double>(v, out);
    }
    return false;
}

Volume make_converted_volume(const std::string& path, const std::array<std::int64_t, 3>& dims,
                             const std::array<double, 3>& spacing, Converted converted) {
    Volume v = make_volume(path, dims, spacing, converted.type, std::move(converted.data), kHostIsBigEndian);
    if (!converted.note.empty()) v.details.push_back(converted.note);
    for (auto& w : converted.warnings) v.warnings.push_back(std::move(w));
    return v;
}

}  // namespace vh::io_detail

// Voxel type helpers, value access and validation of a loaded Volume.
#include "core/volume.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"

namespace vh {

std::size_t voxel_size(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8: return 1;
        case VoxelType::UInt16: return 2;
        case VoxelType::Int16: return 2;
        case VoxelType::Float32: return 4;
    }
    return 0;
}

std::string to_string(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8: return "uint8";
        case VoxelType::UInt16: return "uint16";
        case VoxelType::Int16: return "int16";
        case VoxelType::Float32: return "float32";
    }
    return "?";
}

VoxelType parse_voxel_type(const std::string& raw_name) {
    std::string name = raw_name;
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    if (name == "uint8" || name == "uchar" || name == "unsigned char" || name == "uint8_t" || name == "met_uchar")
        return VoxelType::UInt8;
    if (name == "uint16" || name == "ushort" || name == "unsigned short" || name == "uint16_t" ||
        name == "unsigned short int" || name == "met_ushort")
        return VoxelType::UInt16;
    if (name == "int16" || name == "short" || name == "signed short" || name == "int16_t" || name == "short int" ||
        name == "signed short int" || name == "met_short")
        return VoxelType::Int16;
    if (name == "float32" || name == "float" || name == "met_float") return VoxelType::Float32;
    throw UsageError("unsupported voxel type '" + raw_name + "' (supported: uint8, uint16, int16, float32)");
}

double Volume::value_at(std::int64_t n) const {
    const std::byte* p = data.data() + n * static_cast<std::int64_t>(voxel_size(type));
    switch (type) {
        case VoxelType::UInt8: return static_cast<double>(std::to_integer<std::uint8_t>(*p));
        case VoxelType::UInt16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
        case VoxelType::Int16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
        case VoxelType::Float32: { float v; std::memcpy(&v, p, 4); return v; }
    }
    return 0.0;
}

namespace {

// min and max of n voxels of type T, in T (exact: every T converts to double exactly and in order), one typed pass
// the compiler vectorises (value_at per voxel took about 3 ns: a quarter of an out-of-core run's time in perf).
template <typename T>
std::pair<double, double> typed_min_max(const std::byte* bytes, std::int64_t n) {
    if (n <= 0) return {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    using limits = std::numeric_limits<T>;  // a NaN voxel is skipped, as std::min / std::max on doubles did
    T lo = limits::has_infinity ? limits::infinity() : limits::max();
    T hi = limits::has_infinity ? -limits::infinity() : limits::lowest();
    for (std::int64_t i = 0; i < n; ++i) {
        T v;
        std::memcpy(&v, bytes + i * static_cast<std::int64_t>(sizeof(T)), sizeof(T));
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    return {static_cast<double>(lo), static_cast<double>(hi)};
}

}  // namespace

std::pair<double, double> Volume::min_max() const {
    const std::int64_t n = voxel_count();
    switch (type) {
        case VoxelType::UInt8: return typed_min_max<std::uint8_t>(data.data(), n);
        case VoxelType::UInt16: return typed_min_max<std::uint16_t>(data.data(), n);
        case VoxelType::Int16: return typed_min_max<std::int16_t>(data.data(), n);
        case VoxelType::Float32: return typed_min_max<float>(data.data(), n);
    }
    return {0.0, 0.0};
}

void validate(const Volume& volume) {
    for (int a = 0; a < 3; ++a) {
        if (volume.dims[a] <= 0)
            throw InputError(volume.path, "size along axis " + std::to_string(a) + " is " +
                                              std::to_string(volume.dims[a]) + " (must be positive)");
        if (!std::isfinite(volume.spacing[a]) || volume.spacing[a] <= 0.0)
            throw InputError(volume.path, "spacing along axis " + std::to_string(a) + " is not a positive number");
    }
    const auto expected = static_cast<std::size_t>(volume.voxel_count()) * voxel_size(volume.type);
    if (volume.data.size() != expected)
        throw InputError(volume.path, "holds " + std::to_string(volume.data.size()) + " voxel bytes, expected " +
                                          std::to_string(expected));
    if (volume.type == VoxelType::Float32) {
        const std::int64_t n = volume.voxel_count();
        for (std::int64_t i = 0; i < n; ++i)
            if (!std::isfinite(volume.value_at(i)))
                throw InputError(volume.path, "voxel " + std::to_string(i) + " is NaN or infinite");
    }
}

}  // namespace vh

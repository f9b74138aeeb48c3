// Helpers for the volume reader tests: synthetic voxel data, file writers for each format, gzip/zlib, error checks.
#pragma once
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/byte_order.hpp"
#include "core/volume.hpp"
#include "io/volume_reader.hpp"
#include "support/test_support.hpp"

namespace vh::test::io {

namespace fs = std::filesystem;

inline std::string lower_text(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

// Runs `f`, which must throw InputError whose message starts with `path` and contains `keyword` (any case).
template <typename F>
void expect_input_error(F&& f, const std::string& path, const std::string& keyword) {
    try {
        f();
        ADD_FAILURE() << "expected InputError mentioning '" << keyword << "' for " << path;
    } catch (const InputError& e) {
        const std::string msg = e.what();
        if (std::getenv("VISHIST_TEST_PRINT_ERRORS")) std::printf("    error: %s\n", msg.c_str());
        EXPECT_EQ(msg.rfind(path, 0), 0u) << "message does not start with the path: " << msg;
        EXPECT_NE(lower_text(msg).find(lower_text(keyword)), std::string::npos)
            << "message lacks '" << keyword << "': " << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    }
}

inline void expect_read_error(const fs::path& file, const std::string& keyword) {
    expect_input_error([&] { (void)read_volume(file.string()); }, file.string(), keyword);
}

// Converts host-order elements of `elem` bytes to the requested byte order (host order stays).
inline std::string with_order(std::string bytes, std::size_t elem, bool big_endian) {
    to_host_order(reinterpret_cast<std::byte*>(bytes.data()), bytes.size(), elem, big_endian);
    return bytes;
}

template <typename T>
std::string as_bytes(const std::vector<T>& v) {
    std::string s(v.size() * sizeof(T), '\0');
    std::memcpy(s.data(), v.data(), s.size());
    return s;
}

inline std::string gzip_bytes(const std::string& in) {
    z_stream zs{};
    if (deflateInit2(&zs, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw std::runtime_error("deflateInit2");
    std::string out(deflateBound(&zs, in.size()) + 64, '\0');
    zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    zs.avail_in = static_cast<uInt>(in.size());
    zs.next_out = reinterpret_cast<Bytef*>(out.data());
    zs.avail_out = static_cast<uInt>(out.size());
    if (deflate(&zs, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("deflate");
    out.resize(zs.total_out);
    deflateEnd(&zs);
    return out;
}

inline std::string zlib_bytes(const std::string& in) {
    uLongf n = compressBound(in.size());
    std::string out(n, '\0');
    if (compress2(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(in.data()), in.size(), 6) !=
        Z_OK)
        throw std::runtime_error("compress2");
    out.resize(n);
    return out;
}

// A small synthetic volume with distinct values (5 x 4 x 3 voxels unless told otherwise).
struct Synthetic {
    std::array<std::int64_t, 3> dims{5, 4, 3};
    std::array<double, 3> spacing{0.5, 1.25, 2.0};
    VoxelType type = VoxelType::UInt16;
    std::string host_bytes;  // host byte order

    std::int64_t count() const { return dims[0] * dims[1] * dims[2]; }
    double expected_value(std::int64_t i) const {
        switch (type) {
            case VoxelType::UInt8: return static_cast<double>((i * 37 + 11) % 256);
            case VoxelType::UInt16: return static_cast<double>(i * 1031 + 258);
            case VoxelType::Int16: return static_cast<double>(i * 517 - 15000);
            case VoxelType::Float32: return static_cast<double>(static_cast<float>(i * 0.75 - 20.125));
        }
        return 0;
    }
    std::string bytes(bool big_endian) const { return with_order(host_bytes, voxel_size(type), big_endian); }
};

inline Synthetic make_synthetic(VoxelType type, std::array<std::int64_t, 3> dims = {5, 4, 3}) {
    Synthetic s;
    s.type = type;
    s.dims = dims;
    const std::int64_t n = s.count();
    for (std::int64_t i = 0; i < n; ++i) {
        const double v = s.expected_value(i);
        switch (type) {
            case VoxelType::UInt8: s.host_bytes.push_back(static_cast<char>(static_cast<std::uint8_t>(v))); break;
            case VoxelType::UInt16: s.host_bytes += as_bytes(std::vector<std::uint16_t>{static_cast<std::uint16_t>(v)}); break;
            case VoxelType::Int16: s.host_bytes += as_bytes(std::vector<std::int16_t>{static_cast<std::int16_t>(v)}); break;
            case VoxelType::Float32: s.host_bytes += as_bytes(std::vector<float>{static_cast<float>(v)}); break;
        }
    }
    return s;
}

inline std::string nrrd_type(VoxelType t) {
    switch (t) {
        case VoxelType::UInt8: return "uchar";
        case VoxelType::UInt16: return "ushort";
        case VoxelType::Int16: return "short";
        case VoxelType::Float32: return "float";
    }
    return "?";
}
inline std::string met_type(VoxelType t) {
    switch (t) {
        case VoxelType::UInt8: return "MET_UCHAR";
        case VoxelType::UInt16: return "MET_USHORT";
        case VoxelType::Int16: return "MET_SHORT";
        case VoxelType::Float32: return "MET_FLOAT";
    }
    return "?";
}
inline int nifti_code(VoxelType t) {
    switch (t) {
        case VoxelType::UInt8: return 2;
        case VoxelType::UInt16: return 512;
        case VoxelType::Int16: return 4;
        case VoxelType::Float32: return 16;
    }
    return 0;
}

inline std::string dims_text(const std::array<std::int64_t, 3>& d) {
    return std::to_string(d[0]) + " " + std::to_string(d[1]) + " " + std::to_string(d[2]);
}
inline std::string spacing_text(const std::array<double, 3>& s) {
    return std::to_string(s[0]) + " " + std::to_string(s[1]) + " " + std::to_string(s[2]);
}

// The common NRRD header lines (magic .. endian), without encoding/data file.
inline std::string nrrd_header(const Synthetic& s, bool big_endian) {
    return "NRRD0004\n# synthetic test volume\ntype: " + nrrd_type(s.type) + "\ndimension: 3\nsizes: " +
           dims_text(s.dims) + "\nspacings: " + spacing_text(s.spacing) + "\nendian: " +
           (big_endian ? "big" : "little") + "\n";
}

// NIfTI-1 header + 4 extension bytes (vox_offset 352) followed by `payload`.
struct NiftiOptions {
    std::array<std::int16_t, 8> dim{3, 5, 4, 3, 1, 1, 1, 1};
    std::int16_t datatype = 512;
    std::array<float, 3> pixdim{0.5f, 1.25f, 2.0f};
    float vox_offset = 352;
    float scl_slope = 0, scl_inter = 0;
    bool big_endian = false;
    std::int32_t sizeof_hdr = 348;
    const char* magic = "n+1";
};

template <typename T>
void put(std::string& buf, std::size_t offset, T v, bool big_endian) {
    std::string b(sizeof(T), '\0');
    std::memcpy(b.data(), &v, sizeof(T));
    b = with_order(b, sizeof(T), big_endian);
    buf.replace(offset, sizeof(T), b);
}

inline std::string nifti_file(const NiftiOptions& o, const std::string& payload_in_file_order) {
    std::string h(352, '\0');
    const bool b = o.big_endian;
    put<std::int32_t>(h, 0, o.sizeof_hdr, b);
    for (int i = 0; i < 8; ++i) put<std::int16_t>(h, 40 + 2 * i, o.dim[i], b);
    put<std::int16_t>(h, 70, o.datatype, b);
    put<std::int16_t>(h, 72, 16, b);
    put<float>(h, 76, 1.0f, b);
    for (int i = 0; i < 3; ++i) put<float>(h, 80 + 4 * i, o.pixdim[i], b);
    put<float>(h, 108, o.vox_offset, b);
    put<float>(h, 112, o.scl_slope, b);
    put<float>(h, 116, o.scl_inter, b);
    std::memcpy(h.data() + 344, o.magic, std::strlen(o.magic));
    return h + payload_in_file_order;
}

inline NiftiOptions nifti_options_for(const Synthetic& s) {
    NiftiOptions o;
    o.dim = {3, static_cast<std::int16_t>(s.dims[0]), static_cast<std::int16_t>(s.dims[1]),
             static_cast<std::int16_t>(s.dims[2]), 1, 1, 1, 1};
    o.datatype = static_cast<std::int16_t>(nifti_code(s.type));
    o.pixdim = {static_cast<float>(s.spacing[0]), static_cast<float>(s.spacing[1]), static_cast<float>(s.spacing[2])};
    return o;
}

// Checks dims, spacing, type and every voxel of `v` against `s`.
inline void expect_matches(const Volume& v, const Synthetic& s, VoxelType type, double slope = 1, double inter = 0) {
    EXPECT_EQ(v.dims, s.dims);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(v.spacing[a], s.spacing[a], 1e-6) << "axis " << a;
    ASSERT_EQ(v.type, type);
    ASSERT_EQ(v.data.size(), static_cast<std::size_t>(s.count()) * voxel_size(type));
    for (std::int64_t i = 0; i < s.count(); ++i) {
        const bool scaled = slope != 1 || inter != 0;
        const double want = !scaled ? s.expected_value(i)
                                    : static_cast<double>(static_cast<float>(slope * s.expected_value(i) + inter));
        ASSERT_EQ(v.value_at(i), want) << "voxel " << i;
    }
}

}  // namespace vh::test::io

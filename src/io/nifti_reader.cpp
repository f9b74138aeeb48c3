// NIfTI-1 reader: parses the 348-byte header (either byte order) and loads the voxels (see nifti_reader.hpp).
#include "io/nifti_reader.hpp"

#include <cmath>
#include <cstring>
#include <optional>

#include "core/error.hpp"
#include "io/byte_order.hpp"
#include "io/gzip.hpp"
#include "io/reader_util.hpp"
#include "io/volume_reader.hpp"

namespace vh {

using namespace io_detail;

namespace {

constexpr std::size_t kHeaderBytes = 348;

struct NiftiHeader {
    std::array<std::int16_t, 8> dim{};
    std::int16_t datatype = 0;
    std::array<float, 8> pixdim{};
    float vox_offset = 0, scl_slope = 0, scl_inter = 0;
    bool big_endian = false;
};

std::string datatype_name(int code) {
    switch (code) {
        case 0: return "unknown";
        case 1: return "binary";
        case 2: return "uint8";
        case 4: return "int16";
        case 8: return "int32";
        case 16: return "float32";
        case 32: return "complex64";
        case 64: return "float64";
        case 128: return "rgb24";
        case 256: return "int8";
        case 512: return "uint16";
        case 768: return "uint32";
        case 1024: return "int64";
        case 1280: return "uint64";
        case 1536: return "float128";
        case 1792: return "complex128";
        case 2048: return "complex256";
        case 2304: return "rgba32";
        default: return "code " + std::to_string(code);
    }
}

NiftiHeader parse_header(const Source& src, const std::byte* h) {
    NiftiHeader out;
    const std::int32_t le = load_scalar<std::int32_t>(h, false);
    const std::int32_t be = load_scalar<std::int32_t>(h, true);
    if (le == 348) out.big_endian = false;
    else if (be == 348) out.big_endian = true;
    else if (le == 540 || be == 540) src.fail("NIfTI-2 files are not supported (only NIfTI-1)");
    else src.fail("not a NIfTI-1 file (sizeof_hdr is " + std::to_string(le) + ", expected 348)");
    if (std::memcmp(h + 344, "n+1\0", 4) != 0) {
        if (std::memcmp(h + 344, "ni1\0", 4) == 0)
            src.fail("two-file NIfTI (.hdr/.img, magic 'ni1') is not supported; use a single-file .nii");
        src.fail("not a NIfTI-1 file (missing the 'n+1' magic; Analyze 7.5 is not supported)");
    }
    const bool b = out.big_endian;
    for (int i = 0; i < 8; ++i) out.dim[i] = load_scalar<std::int16_t>(h + 40 + 2 * i, b);
    out.datatype = load_scalar<std::int16_t>(h + 70, b);
    for (int i = 0; i < 8; ++i) out.pixdim[i] = load_scalar<float>(h + 76 + 4 * i, b);
    out.vox_offset = load_scalar<float>(h + 108, b);
    out.scl_slope = load_scalar<float>(h + 112, b);
    out.scl_inter = load_scalar<float>(h + 116, b);
    return out;
}

}  // namespace

Volume read_nifti(const std::string& path) {
    const Source src(path);
    const std::uint64_t size = file_size(src);
    if (size < 2) src.fail("not a NIfTI-1 file (only " + std::to_string(size) + " bytes)");
    const auto magic = read_bytes(src, 0, 2);
    const bool gz = has_gzip_magic(magic.data(), magic.size());

    std::vector<std::byte> compressed;
    std::optional<Inflater> inflater;
    std::vector<std::byte> hbytes;
    if (gz) {
        if (size > kMaxVolumeBytes) src.fail("compressed file of " + std::to_string(size) + " bytes is too large");
        compressed = read_bytes(src, 0, size);
        inflater.emplace(compressed.data(), compressed.size(), Inflater::Format::Gzip, src.fail_fn());
        hbytes.resize(kHeaderBytes);
        inflater->read(hbytes.data(), kHeaderBytes);
    } else {
        if (size < kHeaderBytes)
            src.fail("truncated header: file holds " + std::to_string(size) + " bytes, a NIfTI-1 header needs 348");
        hbytes = read_bytes(src, 0, kHeaderBytes);
    }
    const NiftiHeader h = parse_header(src, hbytes.data());

    // dims: dim[0] in 3..7 with every dimension past the third equal to 1
    const int ndim = h.dim[0];
    if (ndim < 3 || ndim > 7) src.fail("only 3D scalar volumes are supported (dim[0] is " + std::to_string(ndim) + ")");
    for (int i = 4; i <= ndim; ++i)
        if (h.dim[i] != 1)
            src.fail("only 3D scalar volumes are supported (dim[0] is " + std::to_string(ndim) + ", dim[" +
                     std::to_string(i) + "] is " + std::to_string(h.dim[i]) + ")");
    const std::array<std::int64_t, 3> dims{h.dim[1], h.dim[2], h.dim[3]};
    for (int a = 0; a < 3; ++a)
        if (dims[a] <= 0)
            src.fail("dim[" + std::to_string(a + 1) + "] is " + std::to_string(dims[a]) + " (sizes must be positive)");

    VoxelType type;
    switch (h.datatype) {
        case 2: type = VoxelType::UInt8; break;
        case 4: type = VoxelType::Int16; break;
        case 16: type = VoxelType::Float32; break;
        case 512: type = VoxelType::UInt16; break;
        default:
            src.fail("unsupported datatype " + datatype_name(h.datatype) + " (" + std::to_string(h.datatype) +
                     "; supported: uint8, int16, uint16, float32)");
    }

    // Spacing: pixdim[1..3] must be positive finite numbers (zero is an error, not "1").
    std::array<double, 3> spacing{};
    for (int a = 0; a < 3; ++a) {
        const float p = h.pixdim[a + 1];
        if (!std::isfinite(p) || p <= 0)
            src.fail("pixdim[" + std::to_string(a + 1) + "] is " + std::to_string(p) +
                     " (the spacing must be a positive number)");
        spacing[a] = p;
    }

    if (!std::isfinite(h.vox_offset) || h.vox_offset < 348 || h.vox_offset != std::floor(h.vox_offset) ||
        h.vox_offset > 1e12f)
        src.fail("vox_offset is " + std::to_string(h.vox_offset) + " (must be a whole number of at least 348)");
    const auto vox_offset = static_cast<std::uint64_t>(h.vox_offset);

    const std::uint64_t expected = payload_bytes(src, dims, type);
    std::vector<std::byte> bytes;
    if (gz) {
        if (vox_offset + expected > max_inflated_size(size))
            src.fail("truncated data: " + std::to_string(size) + " compressed bytes cannot hold the " +
                     std::to_string(expected) + " bytes the header says");
        inflater->skip(vox_offset - kHeaderBytes);
        bytes.resize(static_cast<std::size_t>(expected));
        inflater->read(bytes.data(), bytes.size());
        inflater->expect_end();
    } else {
        bytes = read_raw_payload(src, vox_offset, false, expected);
    }

    // Scaling: slope 0 (or not finite) means none; (1, 0) is the identity.
    const bool scale = std::isfinite(h.scl_slope) && h.scl_slope != 0 && !(h.scl_slope == 1 && h.scl_inter == 0);
    if (!scale) return make_volume(path, dims, spacing, type, std::move(bytes), h.big_endian);
    if (!std::isfinite(h.scl_inter)) src.fail("scl_inter is not a finite number");
    Volume stored = make_volume(path, dims, spacing, type, std::move(bytes), h.big_endian);
    const std::int64_t n = stored.voxel_count();
    std::vector<std::byte> scaled(static_cast<std::size_t>(n) * 4);
    const double slope = h.scl_slope, inter = h.scl_inter;
    for (std::int64_t i = 0; i < n; ++i) {
        const float f = static_cast<float>(slope * stored.value_at(i) + inter);
        std::memcpy(scaled.data() + 4 * i, &f, 4);
    }
    stored.data.clear();
    stored.data.shrink_to_fit();
    return make_volume(path, dims, spacing, VoxelType::Float32, std::move(scaled), kHostIsBigEndian);
}

}  // namespace vh

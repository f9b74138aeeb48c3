// NIfTI-1/NIfTI-2/Analyze reader: parses the header (either byte order), finds the data (same file or .img), picks
// one volume of a 4D file, converts the datatype and checks sform against pixdim (see nifti_reader.hpp).
#include "io/nifti_reader.hpp"

#include <fstream>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "core/checked_number.hpp"
#include "core/error.hpp"
#include "io/byte_order.hpp"
#include "io/gzip.hpp"
#include "io/reader_util.hpp"
#include "io/stored_type.hpp"
#include "io/volume_reader.hpp"

namespace vh {

using namespace io_detail;

namespace {

constexpr std::size_t kHeader1Bytes = 348;
constexpr std::size_t kHeader2Bytes = 540;

enum class Flavour { Nifti1, Nifti2, Analyze };

struct NiftiHeader {
    Flavour flavour = Flavour::Nifti1;
    bool pair = false;  // header and data in two files (.hdr/.img)
    std::array<std::int64_t, 8> dim{};
    int datatype = 0;
    std::array<double, 8> pixdim{};
    double vox_offset = 0, scl_slope = 0, scl_inter = 0;
    int qform_code = 0, sform_code = 0;
    std::array<double, 3> quatern{};
    std::array<double, 12> srow{};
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

std::optional<StoredType> stored_type_of(int code) {
    switch (code) {
        case 2: return StoredType::UInt8;
        case 4: return StoredType::Int16;
        case 8: return StoredType::Int32;
        case 16: return StoredType::Float32;
        case 64: return StoredType::Float64;
        case 256: return StoredType::Int8;
        case 512: return StoredType::UInt16;
        case 768: return StoredType::UInt32;
        case 1024: return StoredType::Int64;
        case 1280: return StoredType::UInt64;
        default: return std::nullopt;
    }
}

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// sizeof_hdr in the first 4 bytes: 348 (NIfTI-1/Analyze) or 540 (NIfTI-2), in either byte order.
std::optional<std::pair<std::size_t, bool>> header_kind(const std::byte* h) {
    const std::int32_t le = load_scalar<std::int32_t>(h, false);
    const std::int32_t be = load_scalar<std::int32_t>(h, true);
    if (le == 348) return std::pair<std::size_t, bool>{kHeader1Bytes, false};
    if (be == 348) return std::pair<std::size_t, bool>{kHeader1Bytes, true};
    if (le == 540) return std::pair<std::size_t, bool>{kHeader2Bytes, false};
    if (be == 540) return std::pair<std::size_t, bool>{kHeader2Bytes, true};
    return std::nullopt;
}

NiftiHeader parse_header(const Source& src, const std::byte* h, std::size_t size, bool big_endian,
                         bool header_file) {
    NiftiHeader out;
    out.big_endian = big_endian;
    const bool b = big_endian;
    if (size == kHeader2Bytes) {
        out.flavour = Flavour::Nifti2;
        if (std::memcmp(h + 4, "n+2\0", 4) == 0) out.pair = false;
        else if (std::memcmp(h + 4, "ni2\0", 4) == 0) out.pair = true;
        else src.fail("not a NIfTI-2 file (sizeof_hdr is 540 but the magic is not 'n+2' or 'ni2')");
        out.datatype = load_scalar<std::int16_t>(h + 12, b);
        for (int i = 0; i < 8; ++i) out.dim[i] = load_scalar<std::int64_t>(h + 16 + 8 * i, b);
        for (int i = 0; i < 8; ++i) out.pixdim[i] = load_scalar<double>(h + 104 + 8 * i, b);
        out.vox_offset = static_cast<double>(load_scalar<std::int64_t>(h + 168, b));
        out.scl_slope = load_scalar<double>(h + 176, b);
        out.scl_inter = load_scalar<double>(h + 184, b);
        out.qform_code = load_scalar<std::int32_t>(h + 344, b);
        out.sform_code = load_scalar<std::int32_t>(h + 348, b);
        for (int i = 0; i < 3; ++i) out.quatern[i] = load_scalar<double>(h + 352 + 8 * i, b);
        for (int i = 0; i < 12; ++i) out.srow[i] = load_scalar<double>(h + 400 + 8 * i, b);
        return out;
    }
    if (std::memcmp(h + 344, "n+1\0", 4) == 0) {
        out.pair = false;
    } else if (std::memcmp(h + 344, "ni1\0", 4) == 0) {
        if (!header_file)
            src.fail("two-file NIfTI header (magic 'ni1') in a single file: such a header belongs in a .hdr file "
                     "with its data in the .img beside it");
        out.pair = true;
    } else if (header_file) {
        out.flavour = Flavour::Analyze;
        out.pair = true;
    } else {
        src.fail("not a NIfTI-1 file (missing the 'n+1' magic; an Analyze 7.5 header must be a .hdr file)");
    }
    for (int i = 0; i < 8; ++i) out.dim[i] = load_scalar<std::int16_t>(h + 40 + 2 * i, b);
    out.datatype = load_scalar<std::int16_t>(h + 70, b);
    for (int i = 0; i < 8; ++i) out.pixdim[i] = load_scalar<float>(h + 76 + 4 * i, b);
    out.vox_offset = load_scalar<float>(h + 108, b);
    out.scl_slope = load_scalar<float>(h + 112, b);
    out.scl_inter = load_scalar<float>(h + 116, b);
    if (out.flavour != Flavour::Analyze) {
        out.qform_code = load_scalar<std::int16_t>(h + 252, b);
        out.sform_code = load_scalar<std::int16_t>(h + 254, b);
        for (int i = 0; i < 3; ++i) out.quatern[i] = load_scalar<float>(h + 256 + 4 * i, b);
        for (int i = 0; i < 12; ++i) out.srow[i] = load_scalar<float>(h + 280 + 4 * i, b);
    }
    return out;
}

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

}  // namespace

bool looks_like_nifti(const std::string& prefix) {
    if (prefix.size() < 4) return false;
    const auto kind = header_kind(reinterpret_cast<const std::byte*>(prefix.data()));
    if (!kind) return false;
    if (kind->first == kHeader2Bytes) return prefix.size() >= 8 && prefix[4] == 'n' && prefix[6] == '2';
    return prefix.size() >= 348 && prefix[344] == 'n' && prefix[346] == '1';
}

Volume read_nifti(const std::string& path, const ReadOptions& options) {
    // A pair is named by either file: x.hdr (+ x.img) or x.img (+ x.hdr).
    const std::string lname = lower(path);
    std::string header_path = path, data_path = path;
    const bool header_file = ends_with(lname, ".hdr") || ends_with(lname, ".img");
    if (ends_with(lname, ".img")) header_path = path.substr(0, path.size() - 4) + (path.back() == 'G' ? ".HDR" : ".hdr");
    if (ends_with(lname, ".hdr")) data_path = path.substr(0, path.size() - 4) + (path.back() == 'R' ? ".IMG" : ".img");
    const Source src(path, header_path);
    const Source owner_src(path);
    const Source& hsrc = header_path == path ? owner_src : src;

    const std::uint64_t size = file_size(hsrc);
    if (size < 4) hsrc.fail("not a NIfTI-1 file (only " + std::to_string(size) + " bytes)");
    const auto magic = read_bytes(hsrc, 0, 2);
    const bool gz = has_gzip_magic(magic.data(), magic.size());

    std::ifstream compressed;
    std::optional<Inflater> inflater;
    VoxelBytes hbytes(4);
    if (gz) {
        if (size > kMaxVolumeBytes) hsrc.fail("compressed file of " + std::to_string(size) + " bytes is too large");
        compressed = open_input(hsrc);  // streamed: never held in memory beside the volume
        inflater.emplace(stream_reader(compressed), size, Inflater::Format::Gzip, hsrc.fail_fn());
        hbytes.resize(kHeader1Bytes);  // both header sizes hold at least 348 bytes: corrupt streams fail here
        inflater->read(hbytes.data(), kHeader1Bytes);
    } else {
        hbytes = read_bytes(hsrc, 0, 4);
    }
    const auto kind = header_kind(hbytes.data());
    if (!kind)
        hsrc.fail("not a NIfTI-1 file (sizeof_hdr is " + std::to_string(load_scalar<std::int32_t>(hbytes.data(), false)) +
                  ", expected 348, or 540 for NIfTI-2)");
    const std::size_t hsize = kind->first;
    hbytes.resize(hsize);
    if (gz) {
        hbytes.resize(hsize);
        if (hsize > kHeader1Bytes) inflater->read(hbytes.data() + kHeader1Bytes, hsize - kHeader1Bytes);
    } else {
        if (size < hsize)
            hsrc.fail("truncated header: file holds " + std::to_string(size) + " bytes, a " +
                      (hsize == kHeader1Bytes ? "NIfTI-1" : "NIfTI-2") + " header needs " + std::to_string(hsize));
        hbytes = read_bytes(hsrc, 0, hsize);
    }
    const NiftiHeader h = parse_header(hsrc, hbytes.data(), hsize, kind->second, header_file);
    const std::string flavour = h.flavour == Flavour::Nifti2 ? "NIfTI-2" : h.flavour == Flavour::Nifti1 ? "NIfTI-1"
                                                                                                      : "Analyze 7.5";
    if (h.pair && !header_file)
        hsrc.fail(flavour + " header of a two-file pair (magic 'ni2') in a single file: rename it .hdr with its .img");
    if (h.pair && gz) hsrc.fail("gzip-compressed .hdr/.img pairs are not supported");

    // dims: 3D, or 4D (one volume is read); dimensions past the fourth must be 1.
    const std::int64_t ndim = h.dim[0];
    if (ndim < 3 || ndim > 7)
        hsrc.fail("only 3D volumes and 4D series of 3D volumes are supported (dim[0] is " + std::to_string(ndim) + ")");
    for (int i = 5; i <= ndim; ++i)
        if (h.dim[i] != 1)
            hsrc.fail("only 3D volumes and 4D series of 3D volumes are supported (dim[0] is " + std::to_string(ndim) +
                      ", dim[" + std::to_string(i) + "] is " + std::to_string(h.dim[i]) + ")");
    const std::int64_t volumes = ndim >= 4 ? h.dim[4] : 1;
    if (volumes <= 0) hsrc.fail("dim[4] is " + std::to_string(volumes) + " (sizes must be positive)");
    const std::array<std::int64_t, 3> dims{h.dim[1], h.dim[2], h.dim[3]};
    for (int a = 0; a < 3; ++a)
        if (dims[a] <= 0)
            hsrc.fail("dim[" + std::to_string(a + 1) + "] is " + std::to_string(dims[a]) + " (sizes must be positive)");
    if (options.volume_index < 0 || options.volume_index >= volumes)
        hsrc.fail("--volume-index " + std::to_string(options.volume_index) + " is out of range: the file holds " +
                  std::to_string(volumes) + (volumes == 1 ? " volume" : " volumes"));

    const auto stored = stored_type_of(h.datatype);
    if (!stored)
        hsrc.fail("unsupported datatype " + datatype_name(h.datatype) + " (" + std::to_string(h.datatype) +
                  "; supported: uint8, int8, int16, uint16, int32, uint32, int64, uint64, float32, float64)");

    // Spacing: pixdim[1..3] must be positive finite numbers (zero is an error, not "1").
    std::array<double, 3> spacing{};
    for (int a = 0; a < 3; ++a) {
        const double p = h.pixdim[a + 1];
        if (!std::isfinite(p) || p <= 0)
            hsrc.fail("pixdim[" + std::to_string(a + 1) + "] is " + std::to_string(p) +
                      " (the spacing must be a positive number)");
        spacing[a] = p;
    }

    const std::uint64_t min_offset = h.pair ? 0 : hsize;
    if (!std::isfinite(h.vox_offset) || h.vox_offset < static_cast<double>(min_offset) ||
        h.vox_offset != std::floor(h.vox_offset) || h.vox_offset > 1e12)
        hsrc.fail("vox_offset is " + std::to_string(h.vox_offset) + " (must be a whole number of at least " +
                  std::to_string(min_offset) + ")");
    const auto vox_offset = checked_integer<std::uint64_t>(h.vox_offset, path, "vox_offset", min_offset, 1000000000000);

    const std::uint64_t count = payload_bytes(hsrc, dims, VoxelType::UInt8);
    const std::uint64_t volume_bytes = count * stored_size(*stored);
    if (volume_bytes > kMaxVolumeBytes)
        hsrc.fail("dims need " + std::to_string(volume_bytes) + " bytes of " + datatype_name(h.datatype) +
                  ", more than the limit of " + std::to_string(kMaxVolumeBytes) + " bytes (too large for memory)");
    const std::uint64_t all_bytes = volume_bytes * static_cast<std::uint64_t>(volumes);
    const std::uint64_t skip = volume_bytes * static_cast<std::uint64_t>(options.volume_index);
    VoxelBytes bytes;
    if (gz) {
        if (vox_offset + all_bytes > max_inflated_size(size))
            hsrc.fail("truncated data: " + std::to_string(size) + " compressed bytes cannot hold the " +
                      std::to_string(all_bytes) + " bytes the header says");
        inflater->skip(vox_offset - hsize + skip);
        // Room for a float32 result up front: a conversion (scl_slope, wider types) then works in place
        // (io/stored_type.cpp) without a second buffer.
        bytes.reserve(static_cast<std::size_t>(std::max<std::uint64_t>(volume_bytes, count * 4)));
        bytes.resize(static_cast<std::size_t>(volume_bytes));
        inflater->read(bytes.data(), bytes.size());
        inflater->skip(all_bytes - skip - volume_bytes);
        inflater->expect_end();
    } else {
        const Source data_src(path, data_path);
        const Source& dsrc = data_path == path ? owner_src : data_src;
        if (volumes == 1) {
            bytes = read_raw_payload(dsrc, vox_offset, false, volume_bytes);
        } else {
            const std::uint64_t dsize = file_size(dsrc);
            const std::uint64_t avail = dsize > vox_offset ? dsize - vox_offset : 0;
            if (avail < all_bytes)
                dsrc.fail("truncated data: file holds " + std::to_string(avail) + " data bytes, the header says " +
                          std::to_string(all_bytes) + " (" + std::to_string(volumes) + " volumes)");
            if (avail > all_bytes)
                dsrc.fail("size mismatch: file holds " + std::to_string(avail) + " data bytes, the header says " +
                          std::to_string(all_bytes) + " (" + std::to_string(volumes) + " volumes)");
            bytes = read_bytes(dsrc, vox_offset + skip, volume_bytes);
        }
    }

    // Scaling: slope 0 (or not finite) means none; (1, 0) is the identity; any scaling gives float32.
    Rescale rescale;
    if (std::isfinite(h.scl_slope) && h.scl_slope != 0) {
        if (!std::isfinite(h.scl_inter)) hsrc.fail("scl_inter is not a finite number");
        rescale = {h.scl_slope, h.scl_inter};
    }
    Converted converted = convert_stored(std::move(bytes), static_cast<std::size_t>(count), *stored, h.big_endian,
                                         rescale, /*scaled_to_float=*/true, hsrc.fail_fn());
    Volume v = make_converted_volume(path, dims, spacing, std::move(converted));
    v.format = flavour + (h.pair ? " (.hdr/.img pair)" : gz ? " (gzip)" : "");
    v.details.insert(v.details.begin(), "datatype " + datatype_name(h.datatype) +
                                            (h.big_endian ? ", big-endian" : ", little-endian"));
    if (!rescale.identity()) v.details.push_back("scl_slope " + num(rescale.slope) + ", scl_inter " + num(rescale.intercept) + " applied");
    if (volumes > 1) {
        v.details.push_back("volume " + std::to_string(options.volume_index) + " of " + std::to_string(volumes));
        v.warnings.push_back("holds " + std::to_string(volumes) + " volumes; read volume " +
                             std::to_string(options.volume_index) + " (choose another with --volume-index K)");
    }
    // sform scaling versus pixdim: the spacing is pixdim's; a disagreement is worth a warning.
    if (h.sform_code > 0) {
        std::array<double, 3> lengths{};
        for (int j = 0; j < 3; ++j)
            lengths[j] = std::sqrt(h.srow[j] * h.srow[j] + h.srow[4 + j] * h.srow[4 + j] + h.srow[8 + j] * h.srow[8 + j]);
        bool agree = true;
        for (int j = 0; j < 3; ++j)
            if (std::fabs(lengths[j] - spacing[j]) > 1e-4 * std::max(spacing[j], lengths[j])) agree = false;
        if (!agree)
            v.warnings.push_back("the sform's voxel sizes (" + num(lengths[0]) + ", " + num(lengths[1]) + ", " +
                                 num(lengths[2]) + ") disagree with pixdim (" + num(spacing[0]) + ", " +
                                 num(spacing[1]) + ", " + num(spacing[2]) + "); using pixdim");
        v.details.push_back("sform_code " + std::to_string(h.sform_code));
    }
    if (h.qform_code > 0) {
        const double q = h.quatern[0] * h.quatern[0] + h.quatern[1] * h.quatern[1] + h.quatern[2] * h.quatern[2];
        if (!std::isfinite(q) || q > 1.0 + 1e-6)
            v.warnings.push_back("the qform quaternion (b, c, d) has norm above 1 and is invalid; "
                                        "spacing taken from pixdim");
        v.details.push_back("qform_code " + std::to_string(h.qform_code));
    }
    return v;
}

}  // namespace vh

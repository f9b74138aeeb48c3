// DICOM series reader on GDCM: groups files by Series Instance UID, sorts slices along the normal, checks the
// geometry and stacks the decoded (possibly JPEG-compressed) slices into one volume (see dicom_reader.hpp).
#include "io/dicom_reader.hpp"

#include <gdcmDirectory.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmScanner.h>
#include <gdcmTag.h>
#include <gdcmTransferSyntax.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "core/error.hpp"
#include "io/byte_order.hpp"
#include "io/reader_util.hpp"
#include "io/stored_type.hpp"
#include "io/volume_reader.hpp"

namespace vh {

using namespace io_detail;
namespace fs = std::filesystem;

namespace {

const gdcm::Tag kSeriesUid(0x0020, 0x000e);
const gdcm::Tag kPosition(0x0020, 0x0032);
const gdcm::Tag kOrientation(0x0020, 0x0037);
const gdcm::Tag kPixelSpacing(0x0028, 0x0030);
const gdcm::Tag kSlope(0x0028, 0x1053);
const gdcm::Tag kIntercept(0x0028, 0x1052);
const gdcm::Tag kDescription(0x0008, 0x103e);
const gdcm::Tag kModality(0x0008, 0x0060);
const gdcm::Tag kFrames(0x0028, 0x0008);
const gdcm::Tag kSliceThickness(0x0018, 0x0050);

// Relative tolerances of the geometry checks: DICOM decimal strings carry about 6 significant digits.
constexpr double kGapTolerance = 1e-2;      // a gap may differ from the mean gap by 1 %
constexpr double kTiltTolerance = 1e-3;     // off-normal offset per slice, relative to the gap
constexpr double kOrientationTolerance = 1e-4;

std::vector<double> numbers(const char* text) {
    std::vector<double> out;
    if (!text) return out;
    std::string s(text);
    std::replace(s.begin(), s.end(), '\\', ' ');
    for (const auto& word : split_ws(s)) {
        const auto v = parse_double(word);
        if (!v) return {};
        out.push_back(*v);
    }
    return out;
}

std::string text_of(const char* text) { return text ? trim(text) : std::string(); }

std::string number_text(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

using Vec3 = std::array<double, 3>;
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

struct Slice {
    std::string file;
    Vec3 position{};
    double along = 0;  // position along the slice normal
    Rescale rescale;
};

std::string series_list(const std::map<std::string, std::vector<std::string>>& series, const gdcm::Scanner& scan) {
    std::string out;
    for (const auto& [uid, files] : series) {
        if (!out.empty()) out += "; ";
        out += uid + " (" + std::to_string(files.size()) + (files.size() == 1 ? " file" : " files");
        const std::string desc = text_of(scan.GetValue(files.front().c_str(), kDescription));
        const std::string modality = text_of(scan.GetValue(files.front().c_str(), kModality));
        if (!modality.empty()) out += ", " + modality;
        if (!desc.empty()) out += ", '" + desc + "'";
        out += ")";
    }
    return out;
}

bool has_dicm_preamble(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    char buf[132];
    if (!in.read(buf, 132)) return false;
    return std::memcmp(buf + 128, "DICM", 4) == 0;
}

}  // namespace

bool looks_like_dicom(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) return true;
    return has_dicm_preamble(path);
}

Volume read_dicom(const std::string& path, const ReadOptions& options) {
    const Source src(path);
    std::error_code ec;
    const bool is_dir = fs::is_directory(path, ec);
    if (!is_dir) (void)file_size(src);  // missing / unreadable file: the usual message
    const std::string folder = is_dir ? path : fs::path(path).parent_path().string();

    gdcm::Directory dir;
    dir.Load(folder.empty() ? "." : folder, /*recursive=*/true);
    gdcm::Directory::FilenamesType files = dir.GetFilenames();
    std::sort(files.begin(), files.end());
    gdcm::Scanner scan;
    for (const auto& tag : {kSeriesUid, kPosition, kOrientation, kPixelSpacing, kSlope, kIntercept, kDescription,
                            kModality, kFrames, kSliceThickness})
        scan.AddTag(tag);
    if (!scan.Scan(files)) src.fail("DICOM: cannot scan the folder " + folder);

    std::map<std::string, std::vector<std::string>> series;  // uid -> files
    for (const auto& f : files) {
        if (!scan.IsKey(f.c_str())) continue;
        const std::string uid = text_of(scan.GetValue(f.c_str(), kSeriesUid));
        if (uid.empty()) continue;  // DICOMDIR and other non-image objects
        series[uid].push_back(f);
    }
    if (series.empty()) {
        if (!is_dir) src.fail("DICOM: not a readable DICOM image file (no Series Instance UID)");
        src.fail("DICOM: the folder holds no DICOM image files");
    }

    std::string uid = options.series_uid;
    if (!uid.empty()) {
        if (!series.count(uid))
            src.fail("DICOM: no series with UID " + uid + " here; the series are: " + series_list(series, scan));
    } else if (!is_dir && scan.IsKey(path.c_str()) && !text_of(scan.GetValue(path.c_str(), kSeriesUid)).empty()) {
        uid = text_of(scan.GetValue(path.c_str(), kSeriesUid));
    } else if (!is_dir && !scan.IsKey(path.c_str())) {
        src.fail("DICOM: not a readable DICOM image file");
    } else if (series.size() == 1) {
        uid = series.begin()->first;
    } else {
        src.fail("DICOM: the folder holds " + std::to_string(series.size()) +
                 " series; choose one with --series UID: " + series_list(series, scan));
    }
    const std::vector<std::string>& names = series.at(uid);

    // Orientation (one for the whole series) and the slice normal.
    const std::string& first = names.front();
    std::vector<double> iop = numbers(scan.GetValue(first.c_str(), kOrientation));
    std::vector<std::string> warnings;
    if (iop.empty() && names.size() == 1) {
        iop = {1, 0, 0, 0, 1, 0};
    } else if (iop.size() != 6) {
        src.fail("DICOM: series " + uid + ": file " + first + " has no valid Image Orientation (Patient)");
    }
    const Vec3 row{iop[0], iop[1], iop[2]}, col{iop[3], iop[4], iop[5]};
    Vec3 normal = cross(row, col);
    const double nn = norm(normal);
    if (!(nn > 0.5)) src.fail("DICOM: series " + uid + ": Image Orientation (Patient) is degenerate");
    for (double& c : normal) c /= nn;

    std::vector<Slice> slices;
    for (const auto& f : names) {
        Slice s;
        s.file = f;
        const auto o = numbers(scan.GetValue(f.c_str(), kOrientation));
        if (names.size() > 1) {
            if (o.size() != 6) src.fail("DICOM: file " + f + " has no valid Image Orientation (Patient)");
            for (int k = 0; k < 6; ++k)
                if (std::fabs(o[k] - iop[k]) > kOrientationTolerance)
                    src.fail("DICOM: series " + uid + " mixes slice orientations (" + f +
                             " differs from " + first + "); such a series cannot be stacked");
            const auto p = numbers(scan.GetValue(f.c_str(), kPosition));
            if (p.size() != 3) src.fail("DICOM: file " + f + " has no valid Image Position (Patient)");
            s.position = {p[0], p[1], p[2]};
        } else {
            const auto p = numbers(scan.GetValue(f.c_str(), kPosition));
            if (p.size() == 3) s.position = {p[0], p[1], p[2]};
        }
        s.along = dot(s.position, normal);
        const auto slope = numbers(scan.GetValue(f.c_str(), kSlope));
        const auto inter = numbers(scan.GetValue(f.c_str(), kIntercept));
        if (!slope.empty()) s.rescale.slope = slope[0];
        if (!inter.empty()) s.rescale.intercept = inter[0];
        if (s.rescale.slope == 0) src.fail("DICOM: file " + f + " has Rescale Slope 0");
        const auto frames = numbers(scan.GetValue(f.c_str(), kFrames));
        if (!frames.empty() && frames[0] > 1)
            src.fail("DICOM: file " + f + " is a multi-frame image (" + number_text(frames[0]) +
                     " frames); multi-frame (enhanced) DICOM is not supported, only one slice per file");
        slices.push_back(s);
    }
    std::stable_sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.along < b.along; });

    // Geometry checks: distinct positions, even gaps, and steps along the normal (no gantry tilt).
    double slice_spacing = 1.0;
    const std::size_t n = slices.size();
    if (n > 1) {
        std::vector<double> gaps;
        for (std::size_t i = 1; i < n; ++i) {
            const double gap = slices[i].along - slices[i - 1].along;
            if (gap < 1e-6)
                src.fail("DICOM: series " + uid + ": " + slices[i - 1].file + " and " + slices[i].file +
                         " lie at the same position (several volumes or echoes in one series are not supported)");
            gaps.push_back(gap);
        }
        const double mean = (slices.back().along - slices.front().along) / static_cast<double>(n - 1);
        const auto [gmin, gmax] = std::minmax_element(gaps.begin(), gaps.end());
        if (*gmax - *gmin > kGapTolerance * mean)
            src.fail("DICOM: series " + uid + " has uneven slice gaps (" + number_text(*gmin) + " to " +
                     number_text(*gmax) + " mm along the normal; a missing slice?); uneven series are refused, "
                     "not resampled");
        for (std::size_t i = 1; i < n; ++i) {
            Vec3 step{};
            for (int a = 0; a < 3; ++a) step[a] = slices[i].position[a] - slices[i - 1].position[a];
            const double along = dot(step, normal);
            Vec3 across{};
            for (int a = 0; a < 3; ++a) across[a] = step[a] - along * normal[a];
            if (norm(across) > kTiltTolerance * along + 1e-4) {
                const double degrees = std::atan2(norm(across), along) * 180.0 / M_PI;
                src.fail("DICOM: series " + uid + " has a gantry tilt or sheared stack (slices shift " +
                         number_text(norm(across)) + " mm across the normal per slice, " + number_text(degrees) +
                         " degrees); tilted series are refused, not resampled");
            }
        }
        slice_spacing = mean;
    } else {
        const auto t = numbers(scan.GetValue(first.c_str(), kSliceThickness));
        if (!t.empty() && t[0] > 0) slice_spacing = t[0];
        warnings.push_back("DICOM series " + uid + " has one slice; its z spacing is the Slice Thickness (" +
                           number_text(slice_spacing) + ")");
    }

    std::array<double, 3> spacing{1.0, 1.0, slice_spacing};
    const auto ps = numbers(scan.GetValue(first.c_str(), kPixelSpacing));
    if (ps.size() == 2 && ps[0] > 0 && ps[1] > 0) {
        spacing[0] = ps[1];  // Pixel Spacing is (row spacing = between rows, column spacing = between columns)
        spacing[1] = ps[0];
    } else {
        warnings.push_back("DICOM series " + uid + " has no Pixel Spacing; x and y spacing taken as 1");
    }

    // Pixel data, slice by slice (GDCM decodes compressed transfer syntaxes).
    std::int64_t cols = 0, rows = 0;
    StoredType stored = StoredType::UInt16;
    VoxelBytes bytes;
    std::string syntax;
    std::string photometric;
    bool same_rescale = true;
    for (const auto& s : slices)
        if (s.rescale.slope != slices.front().rescale.slope || s.rescale.intercept != slices.front().rescale.intercept)
            same_rescale = false;
    std::vector<double> scaled;  // used only when slices carry different rescales
    for (std::size_t i = 0; i < n; ++i) {
        gdcm::ImageReader reader;
        reader.SetFileName(slices[i].file.c_str());
        if (!reader.Read()) src.fail("DICOM: cannot read the image of " + slices[i].file);
        const gdcm::Image& image = reader.GetImage();
        const gdcm::PixelFormat& pf = image.GetPixelFormat();
        if (pf.GetSamplesPerPixel() != 1)
            src.fail("DICOM: " + slices[i].file + " is a colour image (" + std::to_string(pf.GetSamplesPerPixel()) +
                     " samples per pixel); only greyscale is supported");
        if (image.GetNumberOfDimensions() == 3 && image.GetDimension(2) > 1)
            src.fail("DICOM: " + slices[i].file + " is a multi-frame image; only one slice per file is supported");
        StoredType t;
        const bool is_signed = pf.GetPixelRepresentation() == 1;
        switch (pf.GetBitsAllocated()) {
            case 8: t = is_signed ? StoredType::Int8 : StoredType::UInt8; break;
            case 16: t = is_signed ? StoredType::Int16 : StoredType::UInt16; break;
            case 32:
                t = pf.GetScalarType() == gdcm::PixelFormat::FLOAT32 ? StoredType::Float32
                    : is_signed                                      ? StoredType::Int32
                                                                     : StoredType::UInt32;
                break;
            default:
                src.fail("DICOM: " + slices[i].file + " has " + std::to_string(pf.GetBitsAllocated()) +
                         " bits allocated per pixel (supported: 8, 16, 32)");
        }
        const std::int64_t c = image.GetDimension(0), r = image.GetDimension(1);
        if (i == 0) {
            cols = c, rows = r, stored = t;
            syntax = gdcm::TransferSyntax::GetTSString(image.GetTransferSyntax());
            photometric = trim(gdcm::PhotometricInterpretation::GetPIString(image.GetPhotometricInterpretation()));
            const std::uint64_t total = payload_bytes(src, {cols, rows, static_cast<std::int64_t>(n)}, VoxelType::UInt8);
            if (total * stored_size(t) > kMaxVolumeBytes) src.fail("DICOM: the series is too large for memory");
        } else if (c != cols || r != rows || t != stored) {
            src.fail("DICOM: series " + uid + " mixes slice sizes or pixel types (" + slices[i].file + " is " +
                     std::to_string(c) + " x " + std::to_string(r) + " " + to_string(t) + ", the first slice " +
                     std::to_string(cols) + " x " + std::to_string(rows) + " " + to_string(stored) + ")");
        }
        const std::size_t slice_bytes = static_cast<std::size_t>(cols * rows) * stored_size(t);
        std::vector<char> buffer(image.GetBufferLength());
        if (buffer.size() < slice_bytes || !image.GetBuffer(buffer.data()))
            src.fail("DICOM: cannot decode the pixel data of " + slices[i].file + " (transfer syntax " +
                     gdcm::TransferSyntax::GetTSString(image.GetTransferSyntax()) + ")");
        if (same_rescale) {
            const std::size_t at = bytes.size();
            bytes.resize(at + slice_bytes);
            std::memcpy(bytes.data() + at, buffer.data(), slice_bytes);
        } else {
            VoxelBytes one(slice_bytes);
            std::memcpy(one.data(), buffer.data(), slice_bytes);
            Converted d = convert_stored(std::move(one), static_cast<std::size_t>(cols * rows), t, kHostIsBigEndian,
                                         {1.0, 0.0}, true, src.fail_fn());
            for (std::int64_t k = 0; k < cols * rows; ++k) {
                double v = 0;
                switch (d.type) {
                    case VoxelType::UInt8: v = std::to_integer<std::uint8_t>(d.data[k]); break;
                    case VoxelType::UInt16: { std::uint16_t x; std::memcpy(&x, &d.data[2 * k], 2); v = x; break; }
                    case VoxelType::Int16: { std::int16_t x; std::memcpy(&x, &d.data[2 * k], 2); v = x; break; }
                    case VoxelType::Float32: { float x; std::memcpy(&x, &d.data[4 * k], 4); v = x; break; }
                }
                scaled.push_back(slices[i].rescale.slope * v + slices[i].rescale.intercept);
            }
        }
    }
    const std::array<std::int64_t, 3> dims{cols, rows, static_cast<std::int64_t>(n)};
    Converted converted;
    if (same_rescale) {
        converted = convert_stored(std::move(bytes), static_cast<std::size_t>(cols * rows * n), stored,
                                   kHostIsBigEndian, slices.front().rescale, false, src.fail_fn());
    } else {
        // Per-slice rescales: whole results within +-2^53 are held as integers (so the cast below is exact and
        // defined whatever slope and intercept the file holds), others as float32.
        const bool whole = std::all_of(scaled.begin(), scaled.end(),
                                       [](double v) { return v == std::floor(v) && std::abs(v) <= 0x1p53; });
        VoxelBytes values(scaled.size() * 8);
        for (std::size_t k = 0; k < scaled.size(); ++k) {
            if (whole) {
                const auto v = static_cast<std::int64_t>(scaled[k]);
                std::memcpy(values.data() + 8 * k, &v, 8);
            } else {
                std::memcpy(values.data() + 8 * k, &scaled[k], 8);
            }
        }
        converted = convert_stored(std::move(values), scaled.size(), whole ? StoredType::Int64 : StoredType::Float64,
                                   kHostIsBigEndian, {1.0, 0.0}, false, src.fail_fn());
        converted.note = "stored " + to_string(stored) + " with per-slice Rescale Slope/Intercept, held as " +
                         vh::to_string(converted.type);
    }
    Volume v = make_converted_volume(path, dims, spacing, std::move(converted));
    v.format = "DICOM series";
    v.details.insert(v.details.begin(),
                     {"series " + uid + ", " + std::to_string(n) + " slices sorted by Image Position (Patient)",
                      "transfer syntax " + syntax + ", " + photometric,
                      "orientation row (" + number_text(row[0]) + ", " + number_text(row[1]) + ", " +
                          number_text(row[2]) + ") column (" + number_text(col[0]) + ", " + number_text(col[1]) +
                          ", " + number_text(col[2]) + ")"});
    if (!same_rescale || !slices.front().rescale.identity())
        v.details.push_back("Rescale Slope/Intercept applied");
    for (auto& w : warnings) v.warnings.push_back(std::move(w));
    return v;
}

}  // namespace vh

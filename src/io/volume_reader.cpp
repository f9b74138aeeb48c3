// The table of volume formats and the reader dispatch on the file suffix or content (see volume_reader.hpp).
#include "io/volume_reader.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "io/dicom_reader.hpp"
#include "io/metaimage_reader.hpp"
#include "io/nifti_reader.hpp"
#include "io/nrrd_reader.hpp"
#include "io/raw_reader.hpp"
#include "io/reader_util.hpp"
#include "io/vti_reader.hpp"
#include "io/vtk_legacy_reader.hpp"

namespace vh {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
bool is_nrrd(const std::string& prefix) { return prefix.rfind("NRRD000", 0) == 0; }
bool is_metaimage(const std::string& prefix) { return prefix.rfind("ObjectType", 0) == 0 || prefix.rfind("NDims", 0) == 0; }
bool is_vti(const std::string& prefix) { return prefix.find("<VTKFile") != std::string::npos; }
bool is_dicom_file(const std::string& prefix) { return prefix.size() >= 132 && prefix.compare(128, 4, "DICM") == 0; }
}  // namespace

const std::vector<VolumeFormat>& volume_formats() {
    static const std::vector<VolumeFormat> formats = {
        {"NRRD", {".nrrd", ".nhdr"}, [](const std::string& p, const ReadOptions&) { return read_nrrd(p); }, is_nrrd},
        {"MetaImage", {".mhd", ".mha"}, [](const std::string& p, const ReadOptions&) { return read_metaimage(p); },
         is_metaimage},
        {"NIfTI-1/-2", {".nii", ".nii.gz"}, read_nifti, looks_like_nifti},
        {"Analyze or NIfTI pair", {".hdr", ".img"}, read_nifti},
        {"VTK XML ImageData", {".vti"}, read_vti, is_vti},
        {"legacy VTK STRUCTURED_POINTS", {".vtk"}, read_vtk_legacy, looks_like_vtk_legacy},
        {"DICOM series (a folder or one file)", {".dcm", ".ima"}, read_dicom, is_dicom_file, true},
    };
    return formats;
}

std::string volume_suffixes(const std::string& between_formats, const std::string& between_suffixes) {
    std::string out;
    for (const VolumeFormat& format : volume_formats()) {
        if (!out.empty()) out += between_formats;
        for (std::size_t i = 0; i < format.suffixes.size(); ++i) out += (i ? between_suffixes : "") + format.suffixes[i];
    }
    return out;
}

std::string supported_volume_formats() {
    std::string out;
    for (const VolumeFormat& format : volume_formats()) {
        if (!out.empty()) out += ", ";
        out += std::string(format.name) + " (";
        for (std::size_t i = 0; i < format.suffixes.size(); ++i) out += (i ? "/" : "") + format.suffixes[i];
        out += ")";
    }
    return out + ", or raw data with --dims and --type";
}

Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw) {
    return read_volume(path, raw, ReadOptions{});
}

Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw, const ReadOptions& options) {
    // An explicit raw layout wins: the caller asked to read the bytes as they are.
    if (raw) return read_raw(path, *raw);
    const std::string name = io_detail::lower(path);
    for (const VolumeFormat& format : volume_formats())
        for (const std::string& suffix : format.suffixes)
            if (ends_with(name, suffix)) return format.read(path, options);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        for (const VolumeFormat& format : volume_formats())
            if (format.reads_folders) return format.read(path, options);
    // No known suffix: recognise the content.
    const io_detail::Source src(path);
    const std::string prefix = io_detail::read_prefix(src, 1024);
    for (const VolumeFormat& format : volume_formats())
        if (format.sniff && format.sniff(prefix)) return format.read(path, options);
    throw InputError(path, "unknown volume format: neither the name nor the content matches a format vishist reads "
                           "(supported: " + supported_volume_formats() + ")");
}

}  // namespace vh

// Entry point for reading volumes: picks the reader from the file name, else from the content (see volume_reader.hpp).
#include "io/volume_reader.hpp"

#include <filesystem>

#include "common/error.hpp"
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
}  // namespace

const char* supported_volume_formats() {
    return "NRRD (.nrrd/.nhdr), MetaImage (.mhd/.mha), NIfTI-1/-2 (.nii/.nii.gz), Analyze or NIfTI pairs "
           "(.hdr/.img), DICOM series (a folder or one .dcm file), VTK XML ImageData (.vti), legacy VTK "
           "STRUCTURED_POINTS (.vtk), or raw data with --dims and --type";
}

Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw) {
    return read_volume(path, raw, ReadOptions{});
}

Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw, const ReadOptions& options) {
    // An explicit raw layout wins: the caller asked to read the bytes as they are.
    if (raw) return read_raw(path, *raw);
    const std::string name = io_detail::lower(path);
    if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return read_nrrd(path);
    if (ends_with(name, ".mhd") || ends_with(name, ".mha")) return read_metaimage(path);
    if (ends_with(name, ".nii") || ends_with(name, ".nii.gz") || ends_with(name, ".hdr") || ends_with(name, ".img"))
        return read_nifti(path, options);
    if (ends_with(name, ".vti")) return read_vti(path, options);
    if (ends_with(name, ".vtk")) return read_vtk_legacy(path, options);
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec) || ends_with(name, ".dcm") || ends_with(name, ".ima"))
        return read_dicom(path, options);

    // No known extension: recognise the content.
    const io_detail::Source src(path);
    const std::string prefix = io_detail::read_prefix(src, 1024);
    if (prefix.rfind("NRRD000", 0) == 0) return read_nrrd(path);
    if (looks_like_vtk_legacy(prefix)) return read_vtk_legacy(path, options);
    if (prefix.find("<VTKFile") != std::string::npos) return read_vti(path, options);
    if (looks_like_nifti(prefix)) return read_nifti(path, options);
    if (prefix.size() >= 132 && prefix.compare(128, 4, "DICM") == 0) return read_dicom(path, options);
    if (prefix.rfind("ObjectType", 0) == 0 || prefix.rfind("NDims", 0) == 0) return read_metaimage(path);
    throw InputError(path, std::string("unknown volume format: neither the name nor the content matches a format "
                                       "vishist reads (supported: ") +
                               supported_volume_formats() + ")");
}

}  // namespace vh

// The table of volume formats and the reader dispatch on the file suffix (see volume_reader.hpp).
#include "io/volume_reader.hpp"

#include "core/error.hpp"
#include "io/metaimage_reader.hpp"
#include "io/nifti_reader.hpp"
#include "io/nrrd_reader.hpp"
#include "io/raw_reader.hpp"
#include "io/reader_util.hpp"

namespace vh {

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

const std::vector<VolumeFormat>& volume_formats() {
    static const std::vector<VolumeFormat> formats = {
        {"NRRD", {".nrrd", ".nhdr"}, read_nrrd},
        {"MetaImage", {".mhd", ".mha"}, read_metaimage},
        {"NIfTI", {".nii", ".nii.gz"}, read_nifti},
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

Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw) {
    // An explicit raw layout wins: the caller asked to read the bytes as they are.
    if (raw) return read_raw(path, *raw);
    const std::string name = io_detail::lower(path);
    for (const VolumeFormat& format : volume_formats())
        for (const std::string& suffix : format.suffixes)
            if (ends_with(name, suffix)) return format.read(path);
    throw InputError(path, "unknown volume format (expected " + volume_suffixes("/", "/") +
                               ", or give --dims and --type for raw data)");
}

}  // namespace vh

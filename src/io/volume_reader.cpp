// Entry point for reading volumes: picks the reader from the file name (see volume_reader.hpp).
#include "io/volume_reader.hpp"

#include "common/error.hpp"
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

Volume read_volume(const std::string& path, const std::optional<RawLayout>& raw) {
    // An explicit raw layout wins: the caller asked to read the bytes as they are.
    if (raw) return read_raw(path, *raw);
    const std::string name = io_detail::lower(path);
    if (ends_with(name, ".nrrd") || ends_with(name, ".nhdr")) return read_nrrd(path);
    if (ends_with(name, ".mhd") || ends_with(name, ".mha")) return read_metaimage(path);
    if (ends_with(name, ".nii") || ends_with(name, ".nii.gz")) return read_nifti(path);
    throw InputError(path, "unknown volume format (expected .nrrd/.nhdr/.mhd/.mha/.nii/.nii.gz, or give --dims and "
                           "--type for raw data)");
}

}  // namespace vh

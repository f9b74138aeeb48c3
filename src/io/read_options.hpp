// Choices a file of several volumes needs: which DICOM series, which VTK array, which 4D volume.
#pragma once
#include <cstdint>
#include <string>

namespace vh {

struct ReadOptions {
    std::string series_uid;        // DICOM: Series Instance UID to read when a folder holds several series
    std::string array_name;        // VTK: the point/cell data array to read when there are several
    std::int64_t volume_index = 0; // NIfTI / NRRD: which 3D volume of a 4D file (0-based)
};

}  // namespace vh

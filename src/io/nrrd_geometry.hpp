// NRRD geometry beyond spacings: spacing from axis mins/maxs with centers (as teem does), and the check that
// space directions are orthogonal.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/reader_util.hpp"

namespace vh::io_detail {

// teem's NRRD_SPACING: (max - min) / size for cell-centred axes (teem's default centring), / (size - 1) for
// node-centred ones. `axes` picks the three spatial axes of `sizes`.
std::array<double, 3> nrrd_spacing_from_extent(const Source& src, const std::string& mins, const std::string& maxs,
                                               const std::optional<std::string>& centers,
                                               const std::vector<std::int64_t>& sizes,
                                               const std::array<std::size_t, 3>& axes);

// A one-line warning when the spatial space directions are not orthogonal (the shear is dropped: each axis keeps
// its vector's length as spacing), or nullopt.
std::optional<std::string> nrrd_direction_warning(const std::vector<std::optional<std::vector<double>>>& vectors,
                                                  const std::array<std::size_t, 3>& axes,
                                                  const std::array<double, 3>& spacing);

}  // namespace vh::io_detail

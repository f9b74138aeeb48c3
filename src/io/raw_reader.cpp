// Headerless raw volume reader (see raw_reader.hpp).
#include "io/raw_reader.hpp"

#include <cmath>

#include "io/reader_util.hpp"

namespace vh {

Volume read_raw(const std::string& path, const RawLayout& layout) {
    const io_detail::Source src(path);
    for (int a = 0; a < 3; ++a)
        if (!(layout.spacing[a] > 0) || !std::isfinite(layout.spacing[a]))
            src.fail("spacing along axis " + std::to_string(a) + " must be a positive number");
    const std::uint64_t expected = io_detail::payload_bytes(src, layout.dims, layout.type);
    auto bytes = io_detail::read_raw_payload(src, layout.byte_skip, false, expected);
    return io_detail::make_volume(path, layout.dims, layout.spacing, layout.type, std::move(bytes), layout.big_endian);
}

}  // namespace vh

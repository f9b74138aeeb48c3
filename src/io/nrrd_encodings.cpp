// NRRD bzip2 / ascii / hex data (see nrrd_encodings.hpp).
#include "io/nrrd_encodings.hpp"

#include <bzlib.h>

#include <cctype>
#include <cstring>

#include "io/volume_reader.hpp"

namespace vh::io_detail {

namespace {

std::string canonical(const std::string& encoding) {
    const std::string e = lower(encoding);
    if (e == "bzip2" || e == "bz2") return "bzip2";
    if (e == "ascii" || e == "txt" || e == "text") return "ascii";
    if (e == "hex") return "hex";
    return e;
}

VoxelBytes rest_of_file(const Source& src, std::uint64_t start) {
    const std::uint64_t size = file_size(src);
    if (start > size) src.fail("truncated data: data should start at byte " + std::to_string(start));
    if (size - start > 2 * kMaxVolumeBytes) src.fail("data of " + std::to_string(size - start) + " bytes is too large");
    return read_bytes(src, start, size - start);
}

VoxelBytes bzip2_data(const Source& src, std::uint64_t start, std::uint64_t skip, std::uint64_t expected) {
    VoxelBytes in = rest_of_file(src, start);
    bz_stream s{};
    if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) src.fail("bzip2: cannot start the decompressor");
    struct End { bz_stream* s; ~End() { BZ2_bzDecompressEnd(s); } } end{&s};
    s.next_in = reinterpret_cast<char*>(in.data());
    s.avail_in = static_cast<unsigned>(in.size());  // sizes above 4 GiB of bzip2 input are not expected
    VoxelBytes out(static_cast<std::size_t>(expected));
    std::vector<char> scratch(1 << 16);
    std::uint64_t skipped = 0, produced = 0;
    int rc = BZ_OK;
    while (true) {
        char probe = 0;
        unsigned before = 0;
        if (skipped < skip) {
            s.next_out = scratch.data();
            s.avail_out = static_cast<unsigned>(std::min<std::uint64_t>(scratch.size(), skip - skipped));
        } else if (produced < expected) {
            s.next_out = reinterpret_cast<char*>(out.data() + produced);
            s.avail_out = static_cast<unsigned>(std::min<std::uint64_t>(expected - produced, 1u << 30));
        } else {
            s.next_out = &probe;
            s.avail_out = 1;
        }
        before = s.avail_out;
        rc = BZ2_bzDecompress(&s);
        const unsigned got = before - s.avail_out;
        if (skipped < skip) skipped += got;
        else if (produced < expected) produced += got;
        else if (got > 0) src.fail("bzip2 data is longer than expected (" + std::to_string(expected) + " bytes)");
        if (rc == BZ_STREAM_END) break;
        if (rc != BZ_OK)
            src.fail(rc == BZ_DATA_ERROR || rc == BZ_DATA_ERROR_MAGIC ? "bzip2 data is corrupt"
                                                                       : "bzip2 decompression failed");
        if (s.avail_in == 0 && got == 0) break;  // needs more input than the file holds
    }
    if (skipped < skip || produced < expected)
        src.fail("truncated data: bzip2 data ends after " + std::to_string(produced) + " of " +
                 std::to_string(expected) + " bytes");
    if (rc != BZ_STREAM_END) src.fail("truncated data: the bzip2 stream has no end");
    if (s.avail_in != 0) src.fail("bzip2 data is followed by " + std::to_string(s.avail_in) + " trailing bytes");
    return out;
}

VoxelBytes hex_data(const Source& src, std::uint64_t start, std::uint64_t expected) {
    const VoxelBytes in = rest_of_file(src, start);
    VoxelBytes out;
    out.reserve(static_cast<std::size_t>(expected));
    int half = -1;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const unsigned char c = std::to_integer<unsigned char>(in[i]);
        if (std::isspace(c)) continue;
        if (!std::isxdigit(c)) src.fail("hex data holds '" + std::string(1, static_cast<char>(c)) + "' at byte " +
                                        std::to_string(start + i) + ", not a hex digit");
        const int v = std::isdigit(c) ? c - '0' : std::tolower(c) - 'a' + 10;
        if (half < 0) {
            half = v;
        } else {
            if (out.size() == expected) src.fail("hex data is longer than expected (" + std::to_string(expected) + " bytes)");
            out.push_back(static_cast<std::byte>(half * 16 + v));
            half = -1;
        }
    }
    if (half >= 0) src.fail("truncated data: hex data ends with half a byte");
    if (out.size() < expected)
        src.fail("truncated data: hex data holds " + std::to_string(out.size()) + " bytes, header says " +
                 std::to_string(expected));
    return out;
}

VoxelBytes ascii_data(const Source& src, std::uint64_t start, StoredType type, std::uint64_t count) {
    const VoxelBytes in = rest_of_file(src, start);
    const std::string_view text(reinterpret_cast<const char*>(in.data()), in.size());
    const std::size_t elem = stored_size(type);
    VoxelBytes out(static_cast<std::size_t>(count * elem));
    std::uint64_t n = 0;
    std::size_t i = 0;
    const auto separator = [](char c) { return std::isspace(static_cast<unsigned char>(c)) || c == ','; };
    while (true) {
        while (i < text.size() && separator(text[i])) ++i;
        if (i >= text.size()) break;
        const std::size_t b = i;
        while (i < text.size() && !separator(text[i])) ++i;
        const std::string word(text.substr(b, i - b));
        if (n == count) src.fail("ascii data holds more than the " + std::to_string(count) + " values the header says");
        const auto v = parse_double(word);
        if (!v) src.fail("ascii data value " + std::to_string(n) + " is '" + word + "', not a number");
        if (!encode_element(*v, type, out.data() + n * elem))
            src.fail("ascii data value " + std::to_string(n) + " (" + word + ") does not fit type " + to_string(type));
        ++n;
    }
    if (n < count)
        src.fail("truncated data: ascii data holds " + std::to_string(n) + " values, header says " + std::to_string(count));
    return out;
}

}  // namespace

bool is_extra_nrrd_encoding(const std::string& encoding) {
    const std::string e = canonical(encoding);
    return e == "bzip2" || e == "ascii" || e == "hex";
}

VoxelBytes read_nrrd_encoded(const Source& data, std::uint64_t start, const std::string& encoding,
                                         std::uint64_t byte_skip, StoredType type, std::uint64_t count,
                                         bool& host_order) {
    const std::string e = canonical(encoding);
    const std::uint64_t expected = count * stored_size(type);
    host_order = false;
    if (e == "bzip2") return bzip2_data(data, start, byte_skip, expected);
    if (byte_skip != 0) data.fail("'byte skip' cannot be used with " + e + " encoding");
    if (e == "hex") return hex_data(data, start, expected);
    host_order = true;
    return ascii_data(data, start, type, count);
}

}  // namespace vh::io_detail

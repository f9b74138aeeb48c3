// Shared plumbing of the volume readers (see reader_util.hpp).
#include "io/reader_util.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <system_error>

#include "core/error.hpp"
#include "io/byte_order.hpp"
#include "io/volume_reader.hpp"

namespace vh::io_detail {

namespace fs = std::filesystem;

void Source::fail(const std::string& problem) const {
    if (file == owner) throw InputError(owner, problem);
    throw InputError(owner, "data file " + file + ": " + problem);
}

Inflater::FailFn Source::fail_fn() const {
    return [this](const std::string& problem) { fail(problem); };
}

std::uint64_t file_size(const Source& src) {
    std::error_code ec;
    const auto st = fs::status(src.file, ec);
    if (ec || !fs::exists(st)) src.fail("cannot open: no such file");
    if (fs::is_directory(st)) src.fail("cannot read: is a directory");
    if (!fs::is_regular_file(st)) src.fail("cannot read: not a regular file");
    const auto size = fs::file_size(src.file, ec);
    if (ec) src.fail("cannot read: " + ec.message());
    return size;
}

std::ifstream open_input(const Source& src) {
    std::ifstream in(src.file, std::ios::binary);
    if (!in) src.fail(std::string("cannot open: ") + std::strerror(errno));
    return in;
}

Inflater::ReadFn stream_reader(std::istream& in) {
    return [&in](std::byte* out, std::size_t max) -> std::size_t {
        in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(max));
        return in.gcount() > 0 ? static_cast<std::size_t>(in.gcount()) : 0;
    };
}

VoxelBytes read_bytes(const Source& src, std::uint64_t offset, std::uint64_t n) {
    if (n > std::numeric_limits<std::size_t>::max() ||
        n > static_cast<std::uint64_t>(std::numeric_limits<std::streamsize>::max()))
        src.fail("cannot read " + std::to_string(n) + " bytes at once");
    std::ifstream in = open_input(src);
    in.seekg(static_cast<std::streamoff>(offset));
    VoxelBytes out(static_cast<std::size_t>(n));
    in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
    if (!in || static_cast<std::uint64_t>(in.gcount()) != n)
        src.fail("truncated: could read only " + std::to_string(in.gcount()) + " of " + std::to_string(n) +
                 " bytes at offset " + std::to_string(offset));
    return out;
}

std::string read_prefix(const Source& src, std::size_t max) {
    const std::uint64_t size = file_size(src);
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(size, max));
    std::ifstream in = open_input(src);
    std::string out(n, '\0');
    in.read(out.data(), static_cast<std::streamsize>(n));
    out.resize(static_cast<std::size_t>(in.gcount()));
    return out;
}

std::uint64_t payload_bytes(const Source& src, const std::array<std::int64_t, 3>& dims, VoxelType type) {
    for (int a = 0; a < 3; ++a)
        if (dims[a] <= 0)
            src.fail("size along axis " + std::to_string(a) + " is " + std::to_string(dims[a]) +
                     " (sizes must be positive)");
    const std::string shape = std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                              std::to_string(dims[2]) + " " + to_string(type);
    std::uint64_t bytes = voxel_size(type);
    for (int a = 0; a < 3; ++a)
        if (__builtin_mul_overflow(bytes, static_cast<std::uint64_t>(dims[a]), &bytes))
            src.fail("sizes " + shape + " overflow: the volume's byte count does not fit in 64 bits");
    if (bytes > kMaxVolumeBytes)
        src.fail("sizes " + shape + " need " + std::to_string(bytes) + " bytes, more than the limit of " +
                 std::to_string(kMaxVolumeBytes) + " bytes (too large for memory)");
    return bytes;
}

VoxelBytes read_raw_payload(const Source& src, std::uint64_t offset, bool at_end, std::uint64_t expected) {
    const std::uint64_t size = file_size(src);
    if (at_end) {
        if (size < expected)
            src.fail("truncated data: file holds " + std::to_string(size) + " bytes, header says " +
                     std::to_string(expected));
        return read_bytes(src, size - expected, expected);
    }
    if (offset > size)
        src.fail("truncated data: data should start at byte " + std::to_string(offset) + " but the file holds only " +
                 std::to_string(size) + " bytes");
    const std::uint64_t avail = size - offset;
    const std::string where = offset ? " after skipping " + std::to_string(offset) : std::string();
    if (avail < expected)
        src.fail("truncated data: file holds " + std::to_string(avail) + " data bytes" + where + ", header says " +
                 std::to_string(expected));
    if (avail > expected)
        src.fail("size mismatch: file holds " + std::to_string(avail) + " data bytes" + where + ", header says " +
                 std::to_string(expected));
    return read_bytes(src, offset, expected);
}

VoxelBytes read_compressed_payload(const Source& src, std::uint64_t offset,
                                               std::optional<std::uint64_t> compressed_size, Inflater::Format format,
                                               std::uint64_t skip, std::uint64_t expected) {
    const std::uint64_t size = file_size(src);
    if (offset > size)
        src.fail("truncated data: compressed data should start at byte " + std::to_string(offset) +
                 " but the file holds only " + std::to_string(size) + " bytes");
    std::uint64_t avail = size - offset;
    if (compressed_size) {
        if (*compressed_size > avail)
            src.fail("truncated data: file holds " + std::to_string(avail) + " compressed bytes, header says " +
                     std::to_string(*compressed_size));
        if (*compressed_size < avail)
            src.fail("size mismatch: file holds " + std::to_string(avail) + " compressed bytes, header says " +
                     std::to_string(*compressed_size));
    }
    if (avail > kMaxVolumeBytes) src.fail("compressed data of " + std::to_string(avail) + " bytes is too large");
    std::uint64_t wanted = 0;
    if (__builtin_add_overflow(skip, expected, &wanted) || wanted > max_inflated_size(avail))
        src.fail("truncated data: " + std::to_string(avail) + " compressed bytes cannot hold the " +
                 std::to_string(expected) + " bytes the header says");
    // Streamed through a 1 MiB buffer straight into the volume's buffer: peak memory is the volume plus ~1 MiB.
    std::ifstream in = open_input(src);
    in.seekg(static_cast<std::streamoff>(offset));
    Inflater inflater(stream_reader(in), avail, format, src.fail_fn());
    inflater.skip(skip);
    VoxelBytes out(static_cast<std::size_t>(expected));
    inflater.read(out.data(), out.size());
    inflater.expect_end();
    return out;
}

Volume make_volume(const std::string& path, const std::array<std::int64_t, 3>& dims,
                   const std::array<double, 3>& spacing, VoxelType type, VoxelBytes data,
                   bool stored_big_endian) {
    Volume v;
    v.path = path;
    v.dims = dims;
    v.spacing = spacing;
    v.type = type;
    v.data = std::move(data);
    to_host_order(v.data.data(), v.data.size(), voxel_size(type), stored_big_endian);
    validate(v);
    return v;
}

std::string trim(std::string_view s) {
    const auto ws = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
    std::size_t b = 0, e = s.size();
    while (b < e && ws(s[b])) ++b;
    while (e > b && ws(s[e - 1])) --e;
    return std::string(s.substr(b, e - b));
}

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

std::vector<std::string> split_ws(std::string_view s) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        const std::size_t b = i;
        while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        if (i > b) out.emplace_back(s.substr(b, i - b));
    }
    return out;
}

std::optional<std::int64_t> parse_int(std::string_view s) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    std::int64_t v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

std::optional<double> parse_double(std::string_view s) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    double v = 0;
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
}

std::string resolve_relative(const std::string& header_path, const std::string& name) {
    const fs::path p(name);
    if (p.is_absolute()) return name;
    return (fs::path(header_path).parent_path() / p).string();
}

std::vector<std::string> header_lines(const std::string& prefix, std::size_t& data_offset, bool& terminated) {
    std::vector<std::string> lines;
    std::size_t pos = 0;
    terminated = false;
    while (pos < prefix.size()) {
        std::size_t nl = prefix.find('\n', pos);
        const bool has_nl = nl != std::string::npos;
        if (!has_nl) nl = prefix.size();
        std::string line = prefix.substr(pos, nl - pos);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        pos = has_nl ? nl + 1 : nl;
        if (line.empty() && has_nl) {
            terminated = true;
            break;
        }
        if (!has_nl && !line.empty()) {  // a last line without newline: part of the header only if nothing follows
            lines.push_back(line);
            break;
        }
        lines.push_back(line);
    }
    data_offset = pos;
    return lines;
}

}  // namespace vh::io_detail

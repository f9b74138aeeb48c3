// NRRD reader: parses the header fields vishist needs and loads raw or gzip voxel data (see nrrd_reader.hpp).
#include "io/nrrd_reader.hpp"

#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "io/header_fields.hpp"
#include "io/reader_util.hpp"
#include "io/volume_reader.hpp"

namespace vh {

using namespace io_detail;

namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

std::string canonical_key(const std::string& key) {
    std::string k = lower(trim(key));
    if (k == "datafile") return "data file";
    if (k == "byteskip") return "byte skip";
    if (k == "lineskip") return "line skip";
    if (k == "spacedirections") return "space directions";
    return k;
}

// Parses "(a,b,c)" tuples and "none" entries; returns the norm of each vector (nullopt for none).
std::vector<std::optional<double>> parse_space_directions(const Source& src, const std::string& value) {
    std::vector<std::optional<double>> out;
    std::size_t i = 0;
    const auto bad = [&](const std::string& why) {
        src.fail("field 'space directions' cannot be parsed (" + why + "): '" + value + "'");
    };
    while (true) {
        while (i < value.size() && std::isspace(static_cast<unsigned char>(value[i]))) ++i;
        if (i >= value.size()) break;
        if (value.compare(i, 4, "none") == 0) {
            out.emplace_back(std::nullopt);
            i += 4;
            continue;
        }
        if (value[i] != '(') bad("expected '(' or 'none'");
        const std::size_t close = value.find(')', i);
        if (close == std::string::npos) bad("missing ')'");
        const std::string inner = value.substr(i + 1, close - i - 1);
        double sum = 0;
        std::size_t start = 0;
        int components = 0;
        while (true) {
            const std::size_t comma = inner.find(',', start);
            const std::string part = trim(inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
            const auto v = parse_double(part);
            if (!v) bad("'" + part + "' is not a number");
            sum += *v * *v;
            ++components;
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        if (components < 1) bad("empty vector");
        out.emplace_back(std::sqrt(sum));
        i = close + 1;
    }
    return out;
}

std::uint64_t skip_lines(const Source& src, std::uint64_t offset, std::int64_t lines) {
    if (lines <= 0) return offset;
    const std::uint64_t size = file_size(src);
    std::uint64_t pos = offset;
    std::int64_t found = 0;
    while (pos < size) {
        const std::uint64_t n = std::min<std::uint64_t>(size - pos, 1 << 16);
        const auto chunk = read_bytes(src, pos, n);
        for (std::size_t k = 0; k < chunk.size(); ++k)
            if (chunk[k] == std::byte{'\n'} && ++found == lines) return pos + k + 1;
        pos += n;
    }
    src.fail("truncated data: 'line skip: " + std::to_string(lines) + "' skips past the end of the file");
}

}  // namespace

Volume read_nrrd(const std::string& path) {
    const Source header(path);
    const std::string prefix = read_prefix(header, kMaxHeaderBytes);
    if (prefix.rfind("NRRD000", 0) != 0) header.fail("not a NRRD file (the first line must be NRRD000x)");
    std::size_t data_offset = 0;
    bool terminated = false;
    const std::vector<std::string> lines = header_lines(prefix, data_offset, terminated);

    HeaderFields fields(header, canonical_key);
    for (std::size_t n = 1; n < lines.size(); ++n) {
        const std::string& line = lines[n];
        if (line.empty() || line[0] == '#') continue;
        const auto kv = split_field_line(line, ':');
        if (!kv) header.fail("line " + std::to_string(n + 1) + " is not a 'field: value' line: '" + line + "'");
        const std::size_t colon = line.find(':');
        if (colon + 1 < line.size() && line[colon + 1] == '=') continue;  // key:=value pairs are ignored
        fields.set(kv->first, kv->second);
    }
    const auto field = [&](const std::string& key) { return fields.get(key); };

    // type
    const std::string type_name = fields.required("type");
    VoxelType type;
    try {
        type = parse_voxel_type(type_name);
    } catch (const UsageError&) {
        header.fail("unsupported type '" + type_name + "' (supported: uint8, uint16, int16, float32)");
    }

    // dimension and sizes
    const std::int64_t dimension = fields.required_int("dimension");
    const std::string dim_text = fields.required("dimension"), sizes_text = fields.required("sizes");
    const std::vector<std::int64_t> sizes =
        fields.positive_sizes("sizes", dimension, "dimension is " + std::to_string(dimension));
    // The three spatial axes: dimension 3, or 4 with a first (or last) axis of size 1.
    std::array<std::size_t, 3> axes{0, 1, 2};
    if (dimension == 4 && sizes[0] == 1) axes = {1, 2, 3};
    else if (dimension == 4 && sizes[3] == 1) axes = {0, 1, 2};
    else if (dimension != 3)
        header.fail("only 3D scalar volumes are supported (dimension: " + dim_text + ", sizes: " + sizes_text + ")");
    const std::array<std::int64_t, 3> dims{sizes[axes[0]], sizes[axes[1]], sizes[axes[2]]};

    // spacing
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    if (const auto dirs = field("space directions")) {
        const auto norms = parse_space_directions(header, *dirs);
        if (static_cast<std::int64_t>(norms.size()) != dimension)
            header.fail("field 'space directions' has " + std::to_string(norms.size()) + " entries, dimension is " +
                        std::to_string(dimension));
        for (int a = 0; a < 3; ++a)
            if (norms[axes[a]]) spacing[a] = *norms[axes[a]];
    } else if (const auto sp = field("spacings")) {
        const auto tokens = split_ws(*sp);
        if (static_cast<std::int64_t>(tokens.size()) != dimension)
            header.fail("field 'spacings' has " + std::to_string(tokens.size()) + " values, dimension is " +
                        std::to_string(dimension));
        for (int a = 0; a < 3; ++a) {
            const auto v = parse_double(tokens[axes[a]]);
            if (!v) header.fail("field 'spacings' holds '" + tokens[axes[a]] + "', not a number");
            if (!std::isnan(*v)) spacing[a] = std::fabs(*v);  // NaN = unknown: keep 1
        }
    }
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(spacing[a]) || spacing[a] <= 0)
            header.fail("spacing along axis " + std::to_string(a) + " is " + std::to_string(spacing[a]) +
                        " (must be a positive number)");

    // encoding and endianness
    const std::string encoding = lower(fields.required("encoding"));
    bool gzip = false;
    if (encoding == "gzip" || encoding == "gz") gzip = true;
    else if (encoding != "raw")
        header.fail("unsupported encoding '" + encoding + "' (supported: raw, gzip)");
    bool big_endian = false;
    if (const auto e = field("endian")) {
        const std::string el = lower(*e);
        if (el == "big") big_endian = true;
        else if (el != "little") header.fail("field 'endian' must be 'big' or 'little', not '" + *e + "'");
    } else if (voxel_size(type) > 1) {
        header.fail("missing required field 'endian' (needed for type " + type_name + ")");
    }

    // skips
    const std::int64_t byte_skip = fields.optional_int("byte skip", -1).value_or(0);
    const std::int64_t line_skip = fields.optional_int("line skip", 0).value_or(0);
    if (byte_skip == -1 && gzip) header.fail("'byte skip: -1' is only allowed with raw encoding");

    // data location
    std::optional<Source> data;
    std::uint64_t start = 0;
    if (const auto df = field("data file")) {
        const auto words = split_ws(*df);
        if (df->empty()) header.fail("field 'data file' is empty");
        if (words[0] == "LIST" || df->find('%') != std::string::npos)
            header.fail("multiple data files ('data file: " + *df + "') are not supported");
        data.emplace(path, resolve_relative(path, *df));
    } else {
        if (!terminated) header.fail("no data: the header has no 'data file' field and no blank line before data");
        data.emplace(path);
        start = data_offset;
    }

    const std::uint64_t expected = payload_bytes(header, dims, type);
    start = skip_lines(*data, start, line_skip);
    std::vector<std::byte> bytes;
    if (gzip)
        bytes = read_compressed_payload(*data, start, std::nullopt, Inflater::Format::Auto,
                                        static_cast<std::uint64_t>(byte_skip), expected);
    else
        bytes = read_raw_payload(*data, start + static_cast<std::uint64_t>(std::max<std::int64_t>(byte_skip, 0)),
                                 byte_skip == -1, expected);
    return make_volume(path, dims, spacing, type, std::move(bytes), big_endian);
}

}  // namespace vh

// NRRD reader: parses the header fields vishist needs and loads raw or gzip voxel data (see nrrd_reader.hpp).
#include "io/nrrd_reader.hpp"

#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "io/header_fields.hpp"
#include "io/nrrd_encodings.hpp"
#include "io/reader_util.hpp"
#include "io/stored_type.hpp"
#include "io/byte_order.hpp"
#include "io/nrrd_geometry.hpp"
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

// Parses "(a,b,c)" tuples and "none" entries; returns each vector (nullopt for none).
std::vector<std::optional<std::vector<double>>> parse_space_directions(const Source& src, const std::string& value) {
    std::vector<std::optional<std::vector<double>>> out;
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
        std::vector<double> vec;
        std::size_t start = 0;
        int components = 0;
        while (true) {
            const std::size_t comma = inner.find(',', start);
            const std::string part = trim(inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
            const auto v = parse_double(part);
            if (!v) bad("'" + part + "' is not a number");
            vec.push_back(*v);
            ++components;
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
        if (components < 1) bad("empty vector");
        out.emplace_back(std::move(vec));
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

    // type (types the engine does not hold are converted, see stored_type.hpp)
    const std::string type_name = fields.required("type");
    const std::optional<StoredType> stored = parse_stored_type(type_name);
    if (!stored)
        header.fail("unsupported type '" + type_name + "' (supported: int8, uint8, int16, uint16, int32, uint32, "
                    "int64, uint64, float, double)");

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
    std::vector<std::string> warnings;
    if (const auto dirs = field("space directions")) {
        const auto vectors = parse_space_directions(header, *dirs);
        if (static_cast<std::int64_t>(vectors.size()) != dimension)
            header.fail("field 'space directions' has " + std::to_string(vectors.size()) + " entries, dimension is " +
                        std::to_string(dimension));
        for (int a = 0; a < 3; ++a)
            if (const auto& v = vectors[axes[a]]) {
                double sum = 0;
                for (double c : *v) sum += c * c;
                spacing[a] = std::sqrt(sum);
            }
        if (const auto w = nrrd_direction_warning(vectors, axes, spacing)) warnings.push_back(*w);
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
    } else if (const auto mins = field("axis mins"), maxs = field("axis maxs"); mins && maxs) {
        // "centers" in the NRRD format page; teem's unu writes (and reads) the synonym "centerings".
        const auto centers = field("centers") ? field("centers") : field("centerings");
        spacing = nrrd_spacing_from_extent(header, *mins, *maxs, centers, sizes, axes);
    }
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(spacing[a]) || spacing[a] <= 0)
            header.fail("spacing along axis " + std::to_string(a) + " is " + std::to_string(spacing[a]) +
                        " (must be a positive number)");

    // encoding and endianness
    const std::string encoding = lower(fields.required("encoding"));
    bool gzip = false;
    const bool extra_encoding = is_extra_nrrd_encoding(encoding);
    if (encoding == "gzip" || encoding == "gz") gzip = true;
    else if (encoding != "raw" && !extra_encoding)
        header.fail("unsupported encoding '" + encoding + "' (supported: raw, gzip, bzip2, ascii, hex)");
    bool big_endian = false;
    if (const auto e = field("endian")) {
        const std::string el = lower(*e);
        if (el == "big") big_endian = true;
        else if (el != "little") header.fail("field 'endian' must be 'big' or 'little', not '" + *e + "'");
    } else if (stored_size(*stored) > 1 && encoding != "ascii" && encoding != "txt" && encoding != "text") {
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

    const std::uint64_t count = payload_bytes(header, dims, VoxelType::UInt8);
    if (count * stored_size(*stored) > kMaxVolumeBytes)
        header.fail("sizes need " + std::to_string(count * stored_size(*stored)) + " bytes of " + type_name +
                    ", more than the limit of " + std::to_string(kMaxVolumeBytes) + " bytes (too large for memory)");
    const std::uint64_t expected = count * stored_size(*stored);
    start = skip_lines(*data, start, line_skip);
    VoxelBytes bytes;
    bool host_order = false;
    if (extra_encoding) {
        if (byte_skip == -1) header.fail("'byte skip: -1' is only allowed with raw encoding");
        bytes = read_nrrd_encoded(*data, start, encoding, static_cast<std::uint64_t>(byte_skip), *stored, count,
                                  host_order);
    } else if (gzip)
        bytes = read_compressed_payload(*data, start, std::nullopt, Inflater::Format::Auto,
                                        static_cast<std::uint64_t>(byte_skip), expected);
    else
        bytes = read_raw_payload(*data, start + static_cast<std::uint64_t>(std::max<std::int64_t>(byte_skip, 0)),
                                 byte_skip == -1, expected);
    Converted converted = convert_stored(std::move(bytes), static_cast<std::size_t>(count), *stored,
                                         host_order ? kHostIsBigEndian : big_endian, {}, false, header.fail_fn());
    Volume v = make_converted_volume(path, dims, spacing, std::move(converted));
    v.format = "NRRD (" + encoding + ")";
    v.details.insert(v.details.begin(), "type " + type_name);
    for (auto& w : warnings) v.warnings.push_back(std::move(w));
    return v;
}

}  // namespace vh

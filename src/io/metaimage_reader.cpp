// MetaImage reader: parses "Key = Value" headers and loads raw or zlib voxel data (see metaimage_reader.hpp).
#include "io/metaimage_reader.hpp"

#include <cmath>
#include <map>
#include <optional>

#include "common/error.hpp"
#include "io/reader_util.hpp"
#include "io/volume_reader.hpp"

namespace vh {

using namespace io_detail;

namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t{1} << 20;

bool parse_bool(const Source& src, const std::string& key, const std::string& value) {
    const std::string v = lower(value);
    if (v == "true" || v == "1" || v == "yes") return true;
    if (v == "false" || v == "0" || v == "no") return false;
    src.fail("field '" + key + "' must be True or False, not '" + value + "'");
}

}  // namespace

Volume read_metaimage(const std::string& path) {
    const Source header(path);
    const std::string prefix = read_prefix(header, kMaxHeaderBytes);

    // Lines up to and including ElementDataFile (which ends the header).
    std::map<std::string, std::pair<std::string, std::string>> fields;  // lower key -> (key, value)
    std::size_t pos = 0, data_offset = 0;
    bool saw_data_file = false;
    int line_no = 0;
    while (pos < prefix.size() && !saw_data_file) {
        std::size_t nl = prefix.find('\n', pos);
        if (nl == std::string::npos) nl = prefix.size();
        std::string line = trim(prefix.substr(pos, nl - pos));
        pos = std::min(prefix.size(), nl + 1);
        ++line_no;
        if (line.empty() || line[0] == '#') continue;
        const std::size_t eq = line.find('=');
        if (eq == std::string::npos) {
            if (line_no == 1) header.fail("not a MetaImage file (expected 'Key = Value' lines)");
            header.fail("line " + std::to_string(line_no) + " is not a 'Key = Value' line: '" + line.substr(0, 80) + "'");
        }
        const std::string key = trim(line.substr(0, eq));
        const std::string lk = lower(key);
        fields[lk] = {key, trim(line.substr(eq + 1))};
        if (lk == "elementdatafile") {
            saw_data_file = true;
            data_offset = pos;
        }
    }
    const auto field = [&](const std::string& key) -> std::optional<std::string> {
        const auto it = fields.find(lower(key));
        if (it == fields.end()) return std::nullopt;
        return it->second.second;
    };
    const auto required = [&](const std::string& key) {
        auto v = field(key);
        if (!v) header.fail("missing required field '" + key + "'");
        return *v;
    };
    if (!saw_data_file) {
        if (fields.empty()) header.fail("not a MetaImage file (no 'Key = Value' lines)");
        header.fail("missing required field 'ElementDataFile'");
    }

    if (const auto ot = field("ObjectType"); ot && lower(*ot) != "image")
        header.fail("ObjectType is '" + *ot + "', only Image is supported");

    // NDims, DimSize
    const std::string ndims_text = required("NDims");
    const auto ndims = parse_int(ndims_text);
    if (!ndims) header.fail("field 'NDims' is not a number: '" + ndims_text + "'");
    const std::string dim_text = required("DimSize");
    const auto dim_tokens = split_ws(dim_text);
    if (static_cast<std::int64_t>(dim_tokens.size()) != *ndims)
        header.fail("field 'DimSize' has " + std::to_string(dim_tokens.size()) + " values, NDims is " + ndims_text);
    std::vector<std::int64_t> sizes;
    for (const auto& t : dim_tokens) {
        const auto v = parse_int(t);
        if (!v) header.fail("field 'DimSize' holds '" + t + "', not a whole number");
        if (*v <= 0) header.fail("field 'DimSize' holds " + t + " (sizes must be positive)");
        sizes.push_back(*v);
    }
    if (!(*ndims == 3 || (*ndims == 4 && sizes[3] == 1)))
        header.fail("only 3D scalar volumes are supported (NDims: " + ndims_text + ", DimSize: " + dim_text + ")");
    const std::array<std::int64_t, 3> dims{sizes[0], sizes[1], sizes[2]};

    // spacing
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    std::optional<std::string> sp_key;
    if (field("ElementSpacing")) sp_key = "ElementSpacing";
    else if (field("ElementSize")) sp_key = "ElementSize";
    if (sp_key) {
        const auto tokens = split_ws(*field(*sp_key));
        if (static_cast<std::int64_t>(tokens.size()) < 3)
            header.fail("field '" + *sp_key + "' has " + std::to_string(tokens.size()) + " values, expected " +
                        ndims_text);
        for (int a = 0; a < 3; ++a) {
            const auto v = parse_double(tokens[a]);
            if (!v) header.fail("field '" + *sp_key + "' holds '" + tokens[a] + "', not a number");
            if (!std::isfinite(*v) || *v <= 0)
                header.fail("field '" + *sp_key + "' holds " + tokens[a] + " (spacing must be a positive number)");
            spacing[a] = *v;
        }
    }

    // type, channels, byte order, compression
    const std::string type_name = required("ElementType");
    VoxelType type;
    try {
        type = parse_voxel_type(type_name);
    } catch (const UsageError&) {
        header.fail("unsupported ElementType '" + type_name + "' (supported: MET_UCHAR, MET_USHORT, MET_SHORT, MET_FLOAT)");
    }
    if (const auto ch = field("ElementNumberOfChannels")) {
        const auto v = parse_int(*ch);
        if (!v || *v < 1) header.fail("field 'ElementNumberOfChannels' must be a positive number, not '" + *ch + "'");
        if (*v > 1) header.fail("multi-channel data (ElementNumberOfChannels = " + *ch + ") is not supported");
    }
    if (const auto bd = field("BinaryData"); bd && !parse_bool(header, "BinaryData", *bd))
        header.fail("ASCII data (BinaryData = False) is not supported");
    bool big_endian = false;
    if (const auto msb = field("BinaryDataByteOrderMSB")) big_endian = parse_bool(header, "BinaryDataByteOrderMSB", *msb);
    else if (const auto emsb = field("ElementByteOrderMSB")) big_endian = parse_bool(header, "ElementByteOrderMSB", *emsb);
    bool compressed = false;
    if (const auto cd = field("CompressedData")) compressed = parse_bool(header, "CompressedData", *cd);
    std::optional<std::uint64_t> compressed_size;
    if (const auto cs = field("CompressedDataSize"); cs && compressed) {
        const auto v = parse_int(*cs);
        if (!v || *v < 0) header.fail("field 'CompressedDataSize' must be a non-negative number, not '" + *cs + "'");
        compressed_size = static_cast<std::uint64_t>(*v);
    }
    std::optional<std::int64_t> header_size;
    if (const auto hs = field("HeaderSize")) {
        const auto v = parse_int(*hs);
        if (!v || *v < -1) header.fail("field 'HeaderSize' must be -1 or a non-negative number, not '" + *hs + "'");
        header_size = *v;
    }
    if (compressed && header_size == -1) header.fail("'HeaderSize = -1' cannot be used with compressed data");

    // data location: LOCAL (this file, after the header) or a file relative to the header.
    const std::string data_file = *field("ElementDataFile");
    std::optional<Source> data;
    std::uint64_t offset = 0;
    if (lower(data_file) == "local") {
        data.emplace(path);
        offset = data_offset;
    } else {
        const auto words = split_ws(data_file);
        if (words.empty()) header.fail("field 'ElementDataFile' is empty");
        if (lower(words[0]) == "list" || data_file.find('%') != std::string::npos)
            header.fail("multiple data files ('ElementDataFile = " + data_file + "') are not supported");
        data.emplace(path, resolve_relative(path, data_file));
    }
    // HeaderSize is an offset into the file holding the data (ITK semantics), -1 meaning "the last bytes".
    if (header_size && *header_size >= 0) offset = static_cast<std::uint64_t>(*header_size);

    const std::uint64_t expected = payload_bytes(header, dims, type);
    std::vector<std::byte> bytes =
        compressed ? read_compressed_payload(*data, offset, compressed_size, Inflater::Format::Auto, 0, expected)
                   : read_raw_payload(*data, offset, header_size == -1, expected);
    return make_volume(path, dims, spacing, type, std::move(bytes), big_endian);
}

}  // namespace vh

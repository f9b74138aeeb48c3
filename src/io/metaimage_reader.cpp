// MetaImage reader: parses "Key = Value" headers and loads raw or zlib voxel data (see metaimage_reader.hpp).
#include "io/metaimage_reader.hpp"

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

std::string meta_key(const std::string& key) { return lower(key); }  // MetaImage keys ignore case

}  // namespace

Volume read_metaimage(const std::string& path) {
    const Source header(path);
    const std::string prefix = read_prefix(header, kMaxHeaderBytes);

    // Lines up to and including ElementDataFile (which ends the header).
    HeaderFields fields(header, meta_key);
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
        const auto kv = split_field_line(line, '=');
        if (!kv) {
            if (line_no == 1) header.fail("not a MetaImage file (expected 'Key = Value' lines)");
            header.fail("line " + std::to_string(line_no) + " is not a 'Key = Value' line: '" + line.substr(0, 80) + "'");
        }
        fields.set(kv->first, kv->second);
        if (meta_key(kv->first) == "elementdatafile") {
            saw_data_file = true;
            data_offset = pos;
        }
    }
    const auto field = [&](const std::string& key) { return fields.get(key); };
    if (!saw_data_file) {
        if (fields.empty()) header.fail("not a MetaImage file (no 'Key = Value' lines)");
        header.fail("missing required field 'ElementDataFile'");
    }

    if (const auto ot = field("ObjectType"); ot && lower(*ot) != "image")
        header.fail("ObjectType is '" + *ot + "', only Image is supported");

    // NDims, DimSize
    const std::string ndims_text = fields.required("NDims");
    const std::int64_t ndims = fields.required_int("NDims");
    const std::string dim_text = fields.required("DimSize");
    const std::vector<std::int64_t> sizes = fields.positive_sizes("DimSize", ndims, "NDims is " + ndims_text);
    if (!(ndims == 3 || (ndims == 4 && sizes[3] == 1)))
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
    const std::string type_name = fields.required("ElementType");
    VoxelType type;
    try {
        type = parse_voxel_type(type_name);
    } catch (const UsageError&) {
        header.fail("unsupported ElementType '" + type_name + "' (supported: MET_UCHAR, MET_USHORT, MET_SHORT, MET_FLOAT)");
    }
    if (const auto channels = fields.optional_int("ElementNumberOfChannels", 1); channels && *channels > 1)
        header.fail("multi-channel data (ElementNumberOfChannels = " + *field("ElementNumberOfChannels") +
                    ") is not supported");
    if (fields.optional_bool("BinaryData") == false) header.fail("ASCII data (BinaryData = False) is not supported");
    bool big_endian = false;
    if (const auto msb = fields.optional_bool("BinaryDataByteOrderMSB")) big_endian = *msb;
    else if (const auto emsb = fields.optional_bool("ElementByteOrderMSB")) big_endian = *emsb;
    const bool compressed = fields.optional_bool("CompressedData").value_or(false);
    std::optional<std::uint64_t> compressed_size;
    if (compressed)
        if (const auto cs = fields.optional_int("CompressedDataSize", 0)) compressed_size = static_cast<std::uint64_t>(*cs);
    const std::optional<std::int64_t> header_size = fields.optional_int("HeaderSize", -1);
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
    VoxelBytes bytes =
        compressed ? read_compressed_payload(*data, offset, compressed_size, Inflater::Format::Auto, 0, expected)
                   : read_raw_payload(*data, offset, header_size == -1, expected);
    Volume v = make_volume(path, dims, spacing, type, std::move(bytes), big_endian);
    v.format = std::string("MetaImage (") + (compressed ? "zlib" : "raw") + ")";  // what `info` shows
    return v;
}

}  // namespace vh

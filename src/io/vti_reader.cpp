// VTK XML ImageData reader (see vti_reader.hpp). The XML part is parsed by pugixml; a raw <AppendedData> section is
// binary, so (as VTK itself does) only the text before it goes to the XML parser.
#include "io/vti_reader.hpp"

#include <pugixml.hpp>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <optional>

#include "core/error.hpp"
#include "io/byte_order.hpp"
#include "io/reader_util.hpp"
#include "io/stored_type.hpp"
#include "io/volume_reader.hpp"

namespace vh {

using namespace io_detail;

namespace {

std::optional<VoxelBytes> base64_decode(std::string_view text) {
    static const auto table = [] {
        std::array<int, 256> t{};
        t.fill(-1);
        const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = i;
        return t;
    }();
    VoxelBytes out;
    out.reserve(text.size() / 4 * 3);
    std::uint32_t acc = 0;
    int bits = 0;
    bool padding = false;
    for (char c : text) {
        if (std::isspace(static_cast<unsigned char>(c))) continue;
        if (c == '=') { padding = true; continue; }
        const int v = table[static_cast<unsigned char>(c)];
        if (v < 0 || padding) return std::nullopt;
        acc = (acc << 6) | static_cast<std::uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<std::byte>((acc >> bits) & 0xff));
        }
    }
    return out;
}

// Base64 text of `n` bytes encoded on its own (VTK encodes the header and the data as separate base64 blocks).
std::size_t base64_chars(std::size_t n) { return (n + 2) / 3 * 4; }

struct ArrayInfo {
    std::string name;
    std::string owner;  // "PointData" or "CellData"
    pugi::xml_node node;
};

class VtiFile {
public:
    VtiFile(const std::string& path, const Source& src) : src_(src) {
        const std::uint64_t size = file_size(src);
        if (size > kMaxVolumeBytes * 2) src.fail("VTK XML: file of " + std::to_string(size) + " bytes is too large");
        const auto bytes = read_bytes(src, 0, size);
        content_.assign(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        (void)path;
        std::string xml = content_;
        const std::size_t appended = content_.find("<AppendedData");
        if (appended != std::string::npos) {
            const std::size_t close = content_.find('>', appended);
            if (close == std::string::npos) src.fail("VTK XML: the <AppendedData> tag is not closed");
            pugi::xml_document tag;
            const std::string tag_text = content_.substr(appended, close + 1 - appended);
            if (!tag.load_string((tag_text.back() == '>' && tag_text[tag_text.size() - 2] != '/'
                                      ? tag_text + "</AppendedData>"
                                      : tag_text)
                                     .c_str()))
                src.fail("VTK XML: the <AppendedData> tag is malformed");
            appended_encoding_ = tag.child("AppendedData").attribute("encoding").as_string("raw");
            const std::size_t underscore = content_.find('_', close + 1);
            if (underscore == std::string::npos)
                src.fail("VTK XML: <AppendedData> lacks the '_' that starts the data");
            appended_start_ = underscore + 1;
            xml = content_.substr(0, appended) + "</VTKFile>";
        }
        const pugi::xml_parse_result ok = doc_.load_buffer(xml.data(), xml.size());
        if (!ok)
            src.fail("VTK XML: not well-formed XML (parse error at byte " + std::to_string(ok.offset) + ")");
    }

    pugi::xml_document& doc() { return doc_; }
    const std::string& content() const { return content_; }
    const std::string& appended_encoding() const { return appended_encoding_; }
    std::optional<std::size_t> appended_start() const { return appended_start_; }

private:
    const Source& src_;
    std::string content_;
    pugi::xml_document doc_;
    std::string appended_encoding_;
    std::optional<std::size_t> appended_start_;
};

std::uint64_t load_header_int(const std::byte* p, std::size_t size, bool big_endian) {
    return size == 8 ? load_scalar<std::uint64_t>(p, big_endian) : load_scalar<std::uint32_t>(p, big_endian);
}

}  // namespace

Volume read_vti(const std::string& path, const ReadOptions& options) {
    const Source src(path);
    VtiFile file(path, src);
    const pugi::xml_node root = file.doc().child("VTKFile");
    if (!root) src.fail("VTK XML: no <VTKFile> root element");
    const std::string type = root.attribute("type").as_string();
    if (type != "ImageData")
        src.fail("VTK XML: file type is '" + type + "'; only ImageData (.vti) holds a volume");
    const std::string order = root.attribute("byte_order").as_string("LittleEndian");
    if (order != "LittleEndian" && order != "BigEndian")
        src.fail("VTK XML: byte_order is '" + order + "' (expected LittleEndian or BigEndian)");
    const bool big_endian = order == "BigEndian";
    const std::string header_type = root.attribute("header_type").as_string("UInt32");
    if (header_type != "UInt32" && header_type != "UInt64")
        src.fail("VTK XML: header_type is '" + header_type + "' (expected UInt32 or UInt64)");
    const std::size_t hsize = header_type == "UInt64" ? 8 : 4;
    const std::string compressor = root.attribute("compressor").as_string();
    if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
        src.fail("VTK XML: compressor '" + compressor + "' is not supported (supported: none, vtkZLibDataCompressor)");
    const bool zlib = !compressor.empty();

    const pugi::xml_node image = root.child("ImageData");
    if (!image) src.fail("VTK XML: no <ImageData> element");
    const auto extent_words = split_ws(image.attribute("WholeExtent").as_string());
    if (extent_words.size() != 6) src.fail("VTK XML: WholeExtent must hold 6 numbers");
    std::array<std::int64_t, 6> extent{};
    for (int k = 0; k < 6; ++k) {
        const auto v = parse_int(extent_words[k]);
        if (!v) src.fail("VTK XML: WholeExtent holds '" + extent_words[k] + "', not a whole number");
        extent[k] = *v;
    }
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    if (const auto sp = image.attribute("Spacing")) {
        const auto words = split_ws(sp.as_string());
        if (words.size() != 3) src.fail("VTK XML: Spacing must hold 3 numbers");
        for (int a = 0; a < 3; ++a) {
            const auto v = parse_double(words[a]);
            if (!v || !std::isfinite(*v) || *v == 0)
                src.fail("VTK XML: Spacing holds '" + words[a] + "' (must be a non-zero number)");
            spacing[a] = std::fabs(*v);
        }
    }
    std::vector<pugi::xml_node> pieces;
    for (auto piece : image.children("Piece")) pieces.push_back(piece);
    if (pieces.size() != 1)
        src.fail("VTK XML: " + std::to_string(pieces.size()) + " <Piece> elements; only single-piece files are "
                 "supported");
    const pugi::xml_node piece = pieces.front();

    // Which array.
    std::vector<ArrayInfo> arrays;
    for (const char* owner : {"PointData", "CellData"})
        for (auto a : piece.child(owner).children("DataArray")) arrays.push_back({a.attribute("Name").as_string(), owner, a});
    if (arrays.empty()) src.fail("VTK XML: the piece holds no PointData or CellData arrays");
    std::string names;
    for (const auto& a : arrays) names += (names.empty() ? "" : ", ") + ("'" + a.name + "'");
    const ArrayInfo* chosen = nullptr;
    if (!options.array_name.empty()) {
        for (const auto& a : arrays)
            if (a.name == options.array_name) chosen = &a;
        if (!chosen) src.fail("VTK XML: no array named '" + options.array_name + "' (arrays: " + names + ")");
    } else {
        const std::string active = piece.child("PointData").attribute("Scalars").as_string();
        for (const auto& a : arrays)
            if (!active.empty() && a.owner == "PointData" && a.name == active) chosen = &a;
        if (!chosen && arrays.size() == 1) chosen = &arrays.front();
        if (!chosen) src.fail("VTK XML: several arrays (" + names + "); choose one with --array NAME");
    }
    const pugi::xml_node array = chosen->node;
    const std::string what = "array '" + chosen->name + "'";
    const int components = array.attribute("NumberOfComponents").as_int(1);
    if (components != 1)
        src.fail("VTK XML: " + what + " has " + std::to_string(components) + " components; only scalar arrays "
                 "(one component) are supported");
    const std::string type_name = array.attribute("type").as_string();
    const auto stored = parse_stored_type(type_name);
    if (!stored) src.fail("VTK XML: " + what + " has type '" + type_name + "' (supported: Int8 .. Float64)");

    std::array<std::int64_t, 3> dims{};
    const bool cells = chosen->owner == "CellData";
    for (int a = 0; a < 3; ++a) {
        dims[a] = extent[2 * a + 1] - extent[2 * a] + 1 - (cells ? 1 : 0);
        if (cells && dims[a] == 0) dims[a] = 1;
    }
    const std::uint64_t count = payload_bytes(src, dims, VoxelType::UInt8);
    const std::uint64_t expected = count * stored_size(*stored);

    // The array's bytes.
    const std::string format = array.attribute("format").as_string("ascii");
    VoxelBytes data;
    std::string encoding_note;
    // Decodes the header + payload held in `blob` (already base64-decoded or raw) starting at `at`.
    const auto decode_blocks = [&](const std::byte* blob, std::size_t size) {
        if (!zlib) {
            if (size < hsize) src.fail("VTK XML: " + what + " is truncated (no size header)");
            const std::uint64_t n = load_header_int(blob, hsize, big_endian);
            if (n != expected)
                src.fail("VTK XML: " + what + " holds " + std::to_string(n) + " bytes, the extent needs " +
                         std::to_string(expected));
            if (size - hsize < n) src.fail("VTK XML: " + what + " is truncated");
            return VoxelBytes(blob + hsize, blob + hsize + n);
        }
        if (size < 3 * hsize) src.fail("VTK XML: " + what + " is truncated (no compression header)");
        const std::uint64_t blocks = load_header_int(blob, hsize, big_endian);
        const std::uint64_t block_size = load_header_int(blob + hsize, hsize, big_endian);
        const std::uint64_t last_size = load_header_int(blob + 2 * hsize, hsize, big_endian);
        if (blocks > size / hsize) src.fail("VTK XML: " + what + " has a corrupt compression header");
        const std::uint64_t total = blocks == 0 ? 0 : (blocks - 1) * block_size + (last_size ? last_size : block_size);
        if (total != expected)
            src.fail("VTK XML: " + what + " holds " + std::to_string(total) + " bytes, the extent needs " +
                     std::to_string(expected));
        std::size_t pos = (3 + blocks) * hsize;
        if (pos > size) src.fail("VTK XML: " + what + " is truncated (compression header)");
        VoxelBytes out(static_cast<std::size_t>(total));
        std::size_t produced = 0;
        for (std::uint64_t b = 0; b < blocks; ++b) {
            const std::uint64_t csize = load_header_int(blob + (3 + b) * hsize, hsize, big_endian);
            const std::uint64_t usize = b + 1 == blocks && last_size ? last_size : block_size;
            if (csize > size - pos) src.fail("VTK XML: " + what + " is truncated (compressed block " + std::to_string(b) + ")");
            uLongf got = static_cast<uLongf>(usize);
            const int rc = uncompress(reinterpret_cast<Bytef*>(out.data() + produced), &got,
                                      reinterpret_cast<const Bytef*>(blob + pos), static_cast<uLong>(csize));
            if (rc != Z_OK || got != usize)
                src.fail("VTK XML: " + what + ": compressed block " + std::to_string(b) + " is corrupt");
            produced += usize;
            pos += csize;
        }
        return out;
    };
    // Base64 text of header + data: separately encoded (VTK's writer) or as one block.
    const auto decode_base64 = [&](std::string_view text) {
        std::string compact;
        for (char c : text)
            if (!std::isspace(static_cast<unsigned char>(c))) compact.push_back(c);
        const std::size_t header_bytes_guess = zlib ? 3 * hsize : hsize;
        // Separate blocks: the header's own base64 ends with padding (or is a multiple of 3 bytes).
        std::size_t hchars = base64_chars(header_bytes_guess);
        if (compact.size() >= hchars && compact.find('=') != std::string::npos && compact.find('=') < compact.size() - 2) {
            auto head = base64_decode(std::string_view(compact).substr(0, hchars));
            if (!head) src.fail("VTK XML: " + what + " is not valid base64");
            std::size_t header_bytes = header_bytes_guess;
            if (zlib) {
                const std::uint64_t blocks = load_header_int(head->data(), hsize, big_endian);
                if (blocks > compact.size()) src.fail("VTK XML: " + what + " has a corrupt compression header");
                header_bytes = (3 + blocks) * hsize;
                hchars = base64_chars(header_bytes);
                if (compact.size() < hchars) src.fail("VTK XML: " + what + " is truncated");
                head = base64_decode(std::string_view(compact).substr(0, hchars));
                if (!head) src.fail("VTK XML: " + what + " is not valid base64");
            }
            auto body = base64_decode(std::string_view(compact).substr(hchars));
            if (!body) src.fail("VTK XML: " + what + " is not valid base64");
            head->resize(header_bytes);
            head->insert(head->end(), body->begin(), body->end());
            return decode_blocks(head->data(), head->size());
        }
        auto whole = base64_decode(compact);
        if (!whole) src.fail("VTK XML: " + what + " is not valid base64");
        return decode_blocks(whole->data(), whole->size());
    };

    if (format == "ascii") {
        const auto words = split_ws(array.text().get());
        if (words.size() != count)
            src.fail("VTK XML: " + what + " holds " + std::to_string(words.size()) + " ascii values, the extent needs " +
                     std::to_string(count));
        data.resize(static_cast<std::size_t>(expected));
        for (std::size_t i = 0; i < words.size(); ++i) {
            const auto v = parse_double(words[i]);
            if (!v || !encode_element(*v, *stored, data.data() + i * stored_size(*stored)))
                src.fail("VTK XML: " + what + " value " + std::to_string(i) + " '" + words[i] + "' is not a " +
                         to_string(*stored));
        }
        encoding_note = "ascii";
        Converted c = convert_stored(std::move(data), count, *stored, kHostIsBigEndian, {}, false, src.fail_fn());
        Volume v = make_converted_volume(path, dims, spacing, std::move(c));
        v.format = "VTK XML ImageData (.vti)";
        v.details.insert(v.details.begin(), what + " (" + chosen->owner + ", " + type_name + ", ascii)");
        return v;
    }
    if (format == "binary") {
        data = decode_base64(array.text().get());
        encoding_note = zlib ? "base64, zlib" : "base64";
    } else if (format == "appended") {
        if (!file.appended_start()) src.fail("VTK XML: " + what + " is appended but the file has no <AppendedData>");
        const auto offset = parse_int(array.attribute("offset").as_string());
        if (!offset || *offset < 0) src.fail("VTK XML: " + what + " has no valid offset attribute");
        const std::size_t at = *file.appended_start() + static_cast<std::size_t>(*offset);
        if (at > file.content().size()) src.fail("VTK XML: " + what + " offset lies past the end of the file");
        if (file.appended_encoding() == "raw") {
            data = decode_blocks(reinterpret_cast<const std::byte*>(file.content().data() + at),
                                 file.content().size() - at);
            encoding_note = zlib ? "appended raw, zlib" : "appended raw";
        } else if (file.appended_encoding() == "base64") {
            std::string_view rest(file.content().data() + at, file.content().size() - at);
            const std::size_t end = rest.find_first_of("<");
            data = decode_base64(rest.substr(0, end));
            encoding_note = zlib ? "appended base64, zlib" : "appended base64";
        } else {
            src.fail("VTK XML: AppendedData encoding '" + file.appended_encoding() + "' (expected raw or base64)");
        }
    } else {
        src.fail("VTK XML: " + what + " has format '" + format + "' (expected ascii, binary or appended)");
    }
    Converted c = convert_stored(std::move(data), count, *stored, big_endian, {}, false, src.fail_fn());
    Volume v = make_converted_volume(path, dims, spacing, std::move(c));
    v.format = "VTK XML ImageData (.vti)";
    v.details.insert(v.details.begin(), what + " (" + chosen->owner + ", " + type_name + ", " + encoding_note + ")");
    return v;
}

}  // namespace vh

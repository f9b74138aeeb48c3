// Legacy VTK STRUCTURED_POINTS reader (see vtk_legacy_reader.hpp): a cursor over the file's bytes reads keyword
// lines as text and, in BINARY files, the big-endian arrays as bytes.
#include "io/vtk_legacy_reader.hpp"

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

class Cursor {
public:
    Cursor(std::string bytes, const Source& src) : s_(std::move(bytes)), src_(src) {}
    bool at_end() { skip_space(); return pos_ >= s_.size(); }
    std::string line() {
        const std::size_t nl = s_.find('\n', pos_);
        std::string out = s_.substr(pos_, nl == std::string::npos ? std::string::npos : nl - pos_);
        pos_ = nl == std::string::npos ? s_.size() : nl + 1;
        if (!out.empty() && out.back() == '\r') out.pop_back();
        return out;
    }
    std::string word() {
        skip_space();
        const std::size_t b = pos_;
        while (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
        if (b == pos_) src_.fail("legacy VTK: unexpected end of file");
        return s_.substr(b, pos_ - b);
    }
    double number(const std::string& what) {
        const std::string w = word();
        const auto v = parse_double(w);
        if (!v) src_.fail("legacy VTK: " + what + " holds '" + w + "', not a number");
        return *v;
    }
    std::int64_t integer(const std::string& what) {
        const std::string w = word();
        const auto v = parse_int(w);
        if (!v) src_.fail("legacy VTK: " + what + " holds '" + w + "', not a whole number");
        return *v;
    }
    // Binary data starts after the newline that ends the keyword line.
    std::string_view bytes(std::size_t n, const std::string& what) {
        while (pos_ < s_.size() && s_[pos_] != '\n') {
            if (!std::isspace(static_cast<unsigned char>(s_[pos_])))
                src_.fail("legacy VTK: unexpected text before the binary data of " + what);
            ++pos_;
        }
        if (pos_ < s_.size()) ++pos_;
        if (s_.size() - pos_ < n)
            src_.fail("legacy VTK: " + what + " is truncated: " + std::to_string(s_.size() - pos_) +
                      " bytes left, " + std::to_string(n) + " needed");
        std::string_view out(s_.data() + pos_, n);
        pos_ += n;
        return out;
    }
    std::string peek_word() {
        const std::size_t saved = pos_;
        skip_space();
        std::size_t e = pos_;
        while (e < s_.size() && !std::isspace(static_cast<unsigned char>(s_[e]))) ++e;
        std::string out = s_.substr(pos_, e - pos_);
        pos_ = saved;
        return out;
    }
    void skip_space() {
        while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }

private:
    std::string s_;
    std::size_t pos_ = 0;
    const Source& src_;
};

std::optional<StoredType> vtk_type(const std::string& name) {
    const std::string n = lower(name);
    if (n == "unsigned_char") return StoredType::UInt8;
    if (n == "char" || n == "signed_char") return StoredType::Int8;
    if (n == "unsigned_short") return StoredType::UInt16;
    if (n == "short") return StoredType::Int16;
    if (n == "unsigned_int") return StoredType::UInt32;
    if (n == "int") return StoredType::Int32;
    if (n == "unsigned_long" || n == "vtktypeuint64") return StoredType::UInt64;  // 64-bit long, as VTK on Linux
    if (n == "long" || n == "vtktypeint64") return StoredType::Int64;
    if (n == "float") return StoredType::Float32;
    if (n == "double") return StoredType::Float64;
    return std::nullopt;
}

}  // namespace

bool looks_like_vtk_legacy(const std::string& prefix) { return prefix.rfind("# vtk DataFile", 0) == 0; }

Volume read_vtk_legacy(const std::string& path, const ReadOptions& options) {
    const Source src(path);
    const std::uint64_t size = file_size(src);
    if (size > kMaxVolumeBytes * 2) src.fail("legacy VTK: file of " + std::to_string(size) + " bytes is too large");
    const auto raw = read_bytes(src, 0, size);
    Cursor in(std::string(reinterpret_cast<const char*>(raw.data()), raw.size()), src);
    if (!looks_like_vtk_legacy(in.line())) src.fail("not a legacy VTK file (the first line must be '# vtk DataFile ...')");
    const std::string title = in.line();
    const std::string mode = lower(trim(in.line()));
    if (mode != "ascii" && mode != "binary") src.fail("legacy VTK: third line is '" + mode + "', expected ASCII or BINARY");
    const bool binary = mode == "binary";
    const std::string dataset_kw = lower(in.word());
    if (dataset_kw != "dataset") src.fail("legacy VTK: expected DATASET, found '" + dataset_kw + "'");
    const std::string dataset = in.word();
    if (lower(dataset) != "structured_points")
        src.fail("legacy VTK: DATASET " + dataset + " is not a volume (only STRUCTURED_POINTS is supported)");

    std::optional<std::array<std::int64_t, 3>> point_dims;
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    std::string word;
    while (!in.at_end()) {
        word = lower(in.word());
        if (word == "dimensions") {
            std::array<std::int64_t, 3> d{};
            for (auto& x : d) x = in.integer("DIMENSIONS");
            point_dims = d;
        } else if (word == "spacing" || word == "aspect_ratio") {
            for (int a = 0; a < 3; ++a) {
                const double v = in.number("SPACING");
                if (!std::isfinite(v) || v == 0) src.fail("legacy VTK: SPACING must hold non-zero numbers");
                spacing[a] = std::fabs(v);
            }
        } else if (word == "origin") {
            for (int a = 0; a < 3; ++a) (void)in.number("ORIGIN");
        } else if (word == "point_data" || word == "cell_data") {
            break;
        } else {
            src.fail("legacy VTK: unexpected keyword '" + word + "' in STRUCTURED_POINTS");
        }
    }
    if (!point_dims) src.fail("legacy VTK: missing DIMENSIONS");
    if (word != "point_data" && word != "cell_data") src.fail("legacy VTK: no POINT_DATA or CELL_DATA");

    std::vector<std::string> seen;
    while (true) {
        const bool cells = word == "cell_data";
        const std::int64_t count = in.integer(cells ? "CELL_DATA" : "POINT_DATA");
        std::array<std::int64_t, 3> dims = *point_dims;
        if (cells)
            for (auto& d : dims) d = std::max<std::int64_t>(1, d - 1);
        const std::uint64_t n = payload_bytes(src, dims, VoxelType::UInt8);
        if (static_cast<std::uint64_t>(count) != n)
            src.fail("legacy VTK: " + std::string(cells ? "CELL_DATA" : "POINT_DATA") + " " + std::to_string(count) +
                     " does not match DIMENSIONS (" + std::to_string(n) + " values)");
        while (!in.at_end()) {
            word = lower(in.word());
            if (word == "point_data" || word == "cell_data") break;
            if (word != "scalars")
                src.fail("legacy VTK: attribute " + word + " is not supported (only SCALARS" +
                         (seen.empty() ? std::string() : "; scalars found: " + seen.front()) + ")");
            const std::string name = in.word();
            const std::string type_name = in.word();
            const auto type = vtk_type(type_name);
            if (!type) src.fail("legacy VTK: SCALARS " + name + " has type '" + type_name + "' (not supported)");
            // optional numComp on the same line, then LOOKUP_TABLE (optional in files written by some tools)
            std::string rest = trim(in.line());
            int components = 1;
            if (!rest.empty()) {
                const auto c = parse_int(rest);
                if (!c) src.fail("legacy VTK: SCALARS " + name + ": '" + rest + "' is not a component count");
                components = static_cast<int>(*c);
            }
            if (components != 1)
                src.fail("legacy VTK: SCALARS " + name + " has " + std::to_string(components) +
                         " components; only one is supported");
            in.skip_space();
            if (lower(in.peek_word()) == "lookup_table") {
                (void)in.word();
                (void)in.word();
            }
            const std::size_t elem = stored_size(*type);
            const bool wanted = options.array_name.empty() || options.array_name == name;
            VoxelBytes data(static_cast<std::size_t>(n) * elem);
            if (binary) {
                const auto bytes = in.bytes(static_cast<std::size_t>(n) * elem, "SCALARS " + name);
                std::memcpy(data.data(), bytes.data(), bytes.size());
            } else {
                for (std::uint64_t i = 0; i < n; ++i) {
                    const double v = in.number("SCALARS " + name);
                    if (wanted && !encode_element(v, *type, data.data() + i * elem))
                        src.fail("legacy VTK: SCALARS " + name + " value " + std::to_string(i) + " does not fit " +
                                 type_name);
                }
            }
            seen.push_back(name);
            if (!wanted) continue;
            Converted c = convert_stored(std::move(data), static_cast<std::size_t>(n), *type,
                                         binary ? true : kHostIsBigEndian, {}, false, src.fail_fn());
            Volume v = make_converted_volume(path, dims, spacing, std::move(c));
            v.format = "legacy VTK STRUCTURED_POINTS (.vtk)";
            v.details.insert(v.details.begin(), "SCALARS '" + name + "' (" + type_name + ", " + mode +
                                                    (cells ? ", cell data" : ", point data") + ")");
            return v;
        }
        if (in.at_end()) break;
    }
    if (!options.array_name.empty()) {
        std::string names;
        for (const auto& s : seen) names += (names.empty() ? "" : ", ") + s;
        src.fail("legacy VTK: no SCALARS named '" + options.array_name + "' (found: " + names + ")");
    }
    src.fail("legacy VTK: no SCALARS data (title '" + title + "')");
}

}  // namespace vh

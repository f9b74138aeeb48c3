// TF files holding an exact opacity table (1D or 2D) under a "table" key beside the control points.
#include "tf/tf_table_file.hpp"

#include <fstream>

#include "core/atomic_file.hpp"
#include "core/checked_number.hpp"
#include "core/error.hpp"
#include "io/json_file.hpp"

namespace vh {

using nlohmann::json;

namespace {

const char* rows_name(TfRows kind) {
    switch (kind) {
        case TfRows::Single: return "single";
        case TfRows::PerSlice: return "slice";
        case TfRows::PerView: return "view";
    }
    return "single";
}

}  // namespace

json tf_table_json(const TfTable& table, const TransferFunction& colors) {
    validate(table, "TF table");
    json doc;
    doc["space"] = "normalized";
    const int row = table.row_kind == TfRows::Single ? 0 : table.rows - 1;
    doc["opacity"] = json::array();
    for (int i = 0; i < table.entries; ++i) doc["opacity"].push_back({(i + 0.5) / table.entries, table.at(row, i)});
    if (!colors.color.empty()) {
        // Colours are copied as they are; data-space x would not match "normalized", so such TFs are not allowed.
        if (colors.data_space) throw UsageError("colours of a data-space TF cannot be copied into a table TF");
        doc["color"] = json::array();
        for (const auto& p : colors.color) doc["color"].push_back({p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
    }
    json rows = json::array();
    for (int r = 0; r < table.rows; ++r) {
        json values = json::array();
        for (int i = 0; i < table.entries; ++i) values.push_back(table.at(r, i));
        rows.push_back(std::move(values));
    }
    doc["table"] = {{"entries", table.entries}, {"rows", table.rows}, {"rows_are", rows_name(table.row_kind)},
                    {"alpha", std::move(rows)}};
    return doc;
}

void write_tf_table_file(const TfTable& table, const TransferFunction& colors, const std::string& path) {
    write_text_atomically(path, tf_table_json(table, colors).dump(1) + "\n");
}

std::optional<TfTable> tf_table_from_json(const json& doc, const std::string& what) {
    if (!doc.is_object() || !doc.contains("table")) return std::nullopt;
    TfTable t;
    try {
        const json& j = doc.at("table");
        t.entries = checked_integer<int>(j.at("entries"), what, "table.entries", 1, 65536);
        t.rows = checked_integer<int>(j.at("rows"), what, "table.rows", 1, 1 << 24);
        const std::string kind = j.value("rows_are", std::string("single"));
        if (kind == "single") t.row_kind = TfRows::Single;
        else if (kind == "slice") t.row_kind = TfRows::PerSlice;
        else if (kind == "view") t.row_kind = TfRows::PerView;
        else throw InputError(what, "\"table\".\"rows_are\" must be single, slice or view (got \"" + kind + "\")");
        const json& alpha = j.at("alpha");
        if (t.entries < 1 || t.rows < 1 || !alpha.is_array() || alpha.size() != static_cast<std::size_t>(t.rows))
            throw InputError(what, "\"table\" must hold \"rows\" lists of \"entries\" opacities");
        if (t.row_kind == TfRows::Single && t.rows != 1) throw InputError(what, "a \"single\" table has one row");
        for (const json& row : alpha) {
            if (!row.is_array() || row.size() != static_cast<std::size_t>(t.entries))
                throw InputError(what, "a \"table\" row does not hold \"entries\" opacities");
            for (const json& v : row) {
                t.alpha.push_back(checked_double(v, what, "table.alpha[" + std::to_string(t.alpha.size() / t.entries) + "][" +
                                                     std::to_string(t.alpha.size() % t.entries) + "]", 0.0, 1.0));
            }
        }
        validate(t, what);
    } catch (const json::exception& e) {
        throw InputError(what, "malformed \"table\" (it needs \"entries\", \"rows\" and \"alpha\": rows of numbers)");
    } catch (const UsageError& e) {
        throw InputError(what, e.what());
    }
    return t;
}

namespace {
// The file parsed as JSON, or nullopt when it is not JSON (another tool's TF, FILE#NAME, ParaView's trailing commas).
std::optional<json> json_if_any(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return std::nullopt;
    return doc;
}
}  // namespace

std::optional<TfTable> read_tf_table_if_present(const std::string& path) {
    const auto doc = json_if_any(path);
    return doc ? tf_table_from_json(*doc, path) : std::nullopt;
}

namespace {

TfTable with_entries(TfTable table, const std::string& path, int entries) {
    if (table.entries != entries)
        throw UsageError(path + ": its table has " + std::to_string(table.entries) + " entries but --tf-entries is " +
                         std::to_string(entries));
    return table;
}

}  // namespace

TfTable read_tf_table_file(const std::string& path, int entries, double lo, double hi, double reference_step) {
    if (auto table = read_tf_table_if_present(path)) return with_entries(std::move(*table), path, entries);
    TransferFunction tf = read_transfer_function(path);
    tf.reference_step = reference_step;
    return sample_table(tf, entries, lo, hi);
}

TfTable tf_table_for_run(const std::string& path, const TransferFunction& tf, int entries, double lo, double hi) {
    if (!path.empty())
        if (auto table = read_tf_table_if_present(path)) return with_entries(std::move(*table), path, entries);
    return sample_table(tf, entries, lo, hi);
}

TransferFunction read_tf_colours(const std::string& path) {
    const auto parsed = json_if_any(path);
    if (!parsed) return read_transfer_function(path);  // another tool's TF file: its colours, if any
    const json& doc = *parsed;
    const auto has_colours = [](const json& j) { return j.is_object() && (j.contains("color") || j.contains("RGBPoints")); };
    const bool colours = has_colours(doc) || (doc.is_array() && !doc.empty() && has_colours(doc.front()));
    return colours ? read_transfer_function(path) : TransferFunction{};
}

}  // namespace vh

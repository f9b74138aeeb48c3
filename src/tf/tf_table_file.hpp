// TF files holding an exact opacity table (1D or 2D) under a "table" key beside the control points.
#pragma once
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tf/transfer_function.hpp"

namespace vh {

// Writes a TF JSON readable by read_transfer_function: "opacity" holds control points at the entry centres of
// one row (row 0 of a 1D table, the last = deepest row of a per-slice table), "color" is copied from `colors`,
// and "table" holds the exact table: {"entries": N, "rows": R, "rows_are": "single"|"slice"|"view",
// "alpha": [[row 0], [row 1], ...]} (docs/search.md).
nlohmann::json tf_table_json(const TfTable& table, const TransferFunction& colors);
void write_tf_table_file(const TfTable& table, const TransferFunction& colors, const std::string& path);

// The table of a TF file: its "table" when it has one (entries must equal `entries`), else the control points
// sampled at `entries` entries over [lo, hi] (`reference_step`: the volume's min spacing, for a TF whose opacities
// are per a unit distance; 0 = none known). Throws InputError / UsageError naming the file.
TfTable read_tf_table_file(const std::string& path, int entries, double lo, double hi, double reference_step = 0.0);
// The table a run uses for the TF file `path` (empty: none) already read as `tf`: the file's exact "table" when it
// has one (entries must equal `entries`), else `tf` sampled at `entries` entries over [lo, hi].
TfTable tf_table_for_run(const std::string& path, const TransferFunction& tf, int entries, double lo, double hi);
// The same from parsed JSON (nullopt when it has no "table").
std::optional<TfTable> tf_table_from_json(const nlohmann::json& doc, const std::string& what);
// The exact "table" of a JSON TF file, or nullopt when `path` is not such a file (another TF format, FILE#NAME,
// a JSON TF of control points); errors inside a present table are thrown.
std::optional<TfTable> read_tf_table_if_present(const std::string& path);

// The colour points of a TF file, to copy into a result table file: read_transfer_function of the file when it has
// colours ("color" or ParaView "RGBPoints"), else a TF without colours (a table-only file).
TransferFunction read_tf_colours(const std::string& path);

}  // namespace vh

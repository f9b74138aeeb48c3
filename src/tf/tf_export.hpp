// Transfer-function export to the field's tools: vishist JSON, ParaView preset, Slicer .vp, Inviwo .itf, Voreen .tfi.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tf/transfer_function.hpp"

namespace vh {

// The export targets; one table that parsing, help and docs read.
struct TfExportFormat {
    const char* name;         // --to value
    const char* description;  // for --help
    bool data_space;          // the target holds data values (Slicer) rather than a normalised [0,1] range
};
const std::vector<TfExportFormat>& tf_export_formats();

// The text of `tf` in `format`. A normalised TF exported to a data-space format (and the reverse) needs `range`
// (LO, HI): x = LO + x_normalised * (HI - LO). Throws UsageError for an unknown format or a missing range.
std::string export_transfer_function(const TransferFunction& tf, const std::string& format,
                                     const std::optional<std::pair<double, double>>& range, const std::string& name);

}  // namespace vh

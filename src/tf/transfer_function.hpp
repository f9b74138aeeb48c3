// Transfer functions: piecewise-linear control points from files, and the sampled opacity tables the engine uses.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/tf_table.hpp"

namespace vh {

struct OpacityPoint {
    double x = 0.0;      // normalised value in [0,1] (or a data value while `data_space`)
    double alpha = 0.0;  // opacity in [0,1]
};
struct ColorPoint {
    double x = 0.0;
    std::array<double, 3> rgb{1.0, 1.0, 1.0};
};

// A 1D TF as control points (docs/semantics.md, Classification). Colour is optional and only used for rendering.
struct TransferFunction {
    std::vector<OpacityPoint> opacity;
    std::vector<ColorPoint> color;
    bool data_space = false;  // x given in data values rather than normalised [0,1]
    std::string source;       // file path or a description such as "ramp"
};

// The default TF: a ramp alpha = x.
TransferFunction ramp_transfer_function();

// Reads our JSON ({"opacity": [[x, a], ...], "color": [[x, r, g, b], ...], "space": "data"|"normalized"})
// or a ParaView preset (a list or object with "Points" = x, a, mid, sharp quadruples, optional "RGBPoints").
// Throws InputError naming the file for NaN, alpha outside [0,1], unsorted x, or malformed JSON.
TransferFunction read_transfer_function(const std::string& path);
void write_transfer_function(const TransferFunction& tf, const std::string& path);
// Checks the rules above without a file; `what` names the TF in the message.
void validate(const TransferFunction& tf, const std::string& what);

// Samples the control points at entry centres x = (i + 1/2)/N (docs/semantics.md, Classification); lo/hi convert data-space x.
TfTable sample_table(const TransferFunction& tf, int entries, double lo, double hi);
// Linear interpolation of the colour points at normalised x (white when there are none).
std::array<double, 3> sample_color(const TransferFunction& tf, double x, double lo, double hi);

// A table's opacities, validated (finite, in [0,1]); throws UsageError naming `what`.
void validate(const TfTable& table, const std::string& what);

}  // namespace vh

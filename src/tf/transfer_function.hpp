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
    // (After `source`, so that aggregate initialisers of the fields above keep working.)
    // World distance the opacities hold for (Slicer/VTK scalarOpacityUnitDistance d); 0: they hold for the reference
    // step Δ0 as every vishist table does. sample_table converts them, α' = 1 - (1-α)^(Δ0/d) (docs/semantics.md).
    double opacity_unit_distance = 0.0;
    // Δ0 = min voxel spacing (world units) of the volume the TF is sampled for; used only with a unit distance
    // (bind_reference_step sets it; 0 = not bound).
    double reference_step = 0.0;
};

// The default TF: a ramp alpha = x.
TransferFunction ramp_transfer_function();

// Reads our JSON ({"opacity": [[x, a], ...], "color": [[x, r, g, b], ...], "space": "data"|"normalized"})
// or any format tf_import.hpp lists (ParaView, VolView, Slicer, Inviwo, Voreen, ImageVis3D; FILE#NAME picks a
// preset). Throws InputError naming the file for NaN, alpha outside [0,1], unsorted x, or a malformed file.
TransferFunction read_transfer_function(const std::string& path);
void write_transfer_function(const TransferFunction& tf, const std::string& path);
// Checks the rules above without a file; `what` names the TF in the message.
void validate(const TransferFunction& tf, const std::string& what);

// Samples the control points at entry centres x = (i + 1/2)/N (docs/semantics.md, Classification); lo/hi convert data-space x.
// With an opacity unit distance and a bound reference step (bind_reference_step: every caller that samples for a
// volume binds it), each sampled α is converted to the reference step; unbound, the TF's own α are returned.
TfTable sample_table(const TransferFunction& tf, int entries, double lo, double hi);
// Records the volume's reference step Δ0 = min(spacing) in `tf` (for a TF with an opacity unit distance).
void bind_reference_step(TransferFunction& tf, const std::array<double, 3>& spacing);
// α given per `unit_distance` world units as an opacity per `reference_step`: 1 - (1-α)^(reference_step/unit_distance),
// evaluated as -expm1(ratio·log1p(-α)) so 0 and 1 stay exact.
double opacity_for_reference_step(double alpha, double unit_distance, double reference_step);
// Linear interpolation of the colour points at normalised x (white when there are none).
std::array<double, 3> sample_color(const TransferFunction& tf, double x, double lo, double hi);

// A table's opacities, validated (finite, in [0,1]); throws UsageError naming `what`.
void validate(const TfTable& table, const std::string& what);

}  // namespace vh

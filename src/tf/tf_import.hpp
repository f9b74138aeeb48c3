// Transfer-function import from the field's tools, told by content: vishist JSON, ParaView presets, VolView presets,
// 3D Slicer presets.xml / .vp / .vp.json, Inviwo .itf, Voreen .tfi and ImageVis3D .1dt (FILE#NAME picks a preset).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tf/transfer_function.hpp"

namespace vh {

struct ImportedTf {
    TransferFunction tf;
    std::string format;                 // e.g. "ParaView preset 'Cool to Warm'"
    std::vector<std::string> warnings;  // one line each (the CLI prints them to stderr)
};

namespace tf_detail {
struct TfSource;
}

// The formats import_transfer_function reads: one table that the dispatch and the "supported" list read. A file
// goes to the first refused row its suffix names, else the first row its content tells, else the first its suffix
// names, else the first that guesses it; a new format is one row (and its importer).
struct TfImportFormat {
    const char* name;                   // the tools and files it covers ("Slicer .vp")
    std::vector<std::string> suffixes;  // lower-case name endings that tell it when the content does not
    ImportedTf (*read)(const tf_detail::TfSource& src);
    bool (*told_by_content)(std::string_view text);  // text from its first non-space character (never empty)
    bool (*guessed_from)(std::string_view text);     // the whole text of a file whose name and content tell nothing
    bool refused = false;                            // recognised to be refused with a clear message (read fails)
};
const std::vector<TfImportFormat>& tf_import_formats();
// "vishist JSON, ParaView/VolView presets, ...": every format read, for messages and help.
std::string supported_tf_formats();

// `spec` is FILE or FILE#NAME (NAME selects a preset in a file of several; a file whose name contains '#' is read
// whole when it exists). Throws InputError naming the file, the format recognised and the problem.
ImportedTf import_transfer_function(const std::string& spec);
// The same for a file's text already in memory (an upload): `name` stands for the path in messages and tells the
// format where the content does not (.vp, .1dt, .2dt); `preset` is FILE#NAME's NAME ("" = none).
ImportedTf import_transfer_function_text(std::string text, const std::string& name, const std::string& preset = "");

namespace tf_detail {

// What every importer gets: the path (for messages), the whole text and the preset name asked for ("" = none).
struct TfSource {
    std::string path;
    std::string text;
    std::string preset;
    [[noreturn]] void fail(const std::string& format, const std::string& problem) const;
};

// The numbers of a whitespace-separated list (text files, XML attribute/element text); a word that is not a whole
// number literal fails through `src`, naming `what`.
std::vector<double> whitespace_numbers(const TfSource& src, const std::string& format, const std::string& text,
                                       const std::string& what);
// Slicer's "N v1 v2 ..." lists (.vp lines, .mrml attributes): a count N, checked before any cast, then N values
// in groups of `group`; returns the N values.
std::vector<double> counted_numbers(const TfSource& src, const std::string& format, const std::string& text,
                                    std::size_t group, const std::string& what);

// Piecewise segments with VTK's midpoint/sharpness, sampled as vtkPiecewiseFunction does (SPEC-free; see
// docs/formats.md): returns the value between nodes (x0,y0,m0,s0) and (x1,y1) at t in [0,1].
double vtk_segment_value(double y0, double y1, double midpoint, double sharpness, double t);
// Appends the opacity nodes (x, y, midpoint, sharpness) to `tf`, subdividing segments whose midpoint/sharpness
// are not the linear default (0.5, 0) into `kVtkSubdivisions` linear pieces.
inline constexpr int kVtkSubdivisions = 64;
void add_vtk_opacity_nodes(TransferFunction& tf, const std::vector<std::array<double, 4>>& nodes);

// Importers, each for one family; they fill `out` or fail through `src`.
ImportedTf import_json_tf(const TfSource& src);       // vishist, ParaView, VolView, Slicer .vp.json
ImportedTf import_xml_tf(const TfSource& src);        // Slicer presets.xml, Inviwo .itf, Voreen .tfi
ImportedTf import_slicer_vp(const TfSource& src);     // Slicer .vp (text)
ImportedTf import_imagevis_1dt(const TfSource& src);  // ImageVis3D .1dt (text)

}  // namespace tf_detail
}  // namespace vh

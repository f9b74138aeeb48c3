// The CPU reference of docs/semantics.md in plain double-precision C++: the oracle every kernel test compares against.
#pragma once
#include <vector>

#include "core/volume.hpp"
#include "core/histogram_types.hpp"
#include "tf/transfer_function.hpp"

namespace vh {

// Field value f(p) at a world point p inside the box (docs/semantics.md, Sampling), trilinear or nearest, in double.
double reference_sample(const Volume& volume, double px, double py, double pz, Interpolation interpolation);

// Opacity correction (docs/semantics.md), -expm1(ratio * log1p(-alpha)), exact at 0 and 1.
double corrected_opacity(double alpha, double step_ratio);

// Per TF entry (and row) the pair (corrected alpha, 1 - corrected alpha) the kernels read, in double (rounded to
// float for float runs); 1 - alpha is computed directly so it keeps its relative precision near alpha = 1.
std::vector<double> corrected_tf_pairs(const TfTable& tf, double step_ratio);

// Value range used for classification: settings.range or the volume's min/max.
std::pair<double, double> value_range(const Volume& volume, const HistogramSettings& settings);

// One view's histogram computed sample by sample, testing every sample against the box.
// `view_index` selects the row of a per-view TF. Uses up to `threads` threads; the result does not depend on it.
ViewHistogram reference_histogram(const Volume& volume, const TfTable& tf, const HistogramSettings& settings,
                                  const View& view, int view_index = 0, int threads = 2);

}  // namespace vh

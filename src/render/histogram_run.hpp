// The metadata of a histogram file (volume, settings, image, device, TF) filled from one computation.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "core/histogram_run.hpp"
#include "core/volume.hpp"

namespace vh {

// A HistogramRun for `views` computed on `volume` with `settings` over the value range `range`.
HistogramRun make_histogram_run(const Volume& volume, const HistogramSettings& settings, std::pair<double, double> range,
                                const std::string& device, const std::string& tf_source,
                                std::vector<ViewHistogram> views);

}  // namespace vh

// Conversions between the public API's value types and the engine's internal ones (one place for each mapping).
#pragma once
#include "core_includes.hpp"
#include <vishist/types.hpp>

namespace vishist {

// The host volume behind a vishist::Volume, with its min/max scanned once.
struct Volume::Impl {
    vh::Volume volume;
    std::pair<double, double> min_max;
};

}  // namespace vishist

namespace vishist::detail {

vh::HistogramSettings to_internal(const HistogramSettings& settings);
HistogramSettings from_internal(const vh::HistogramSettings& settings);
vh::RenderSettings to_internal(const RenderSettings& settings, std::optional<std::pair<int, int>> size);
vh::TransferFunction to_internal(const TransferFunction& tf);
TransferFunction from_internal(const vh::TransferFunction& tf);
vh::View to_internal(const View& view);
Histogram from_internal(const vh::ViewHistogram& histogram);
vh::ViewHistogram to_internal(const Histogram& histogram);
vh::VoxelType to_internal(VoxelType type);
VoxelType from_internal(vh::VoxelType type);

}  // namespace vishist::detail

// Field-by-field mappings between the public value types and the engine's.
#include "api/conversions.hpp"


namespace vishist::detail {

vh::VoxelType to_internal(VoxelType type) {
    switch (type) {
        case VoxelType::UInt8: return vh::VoxelType::UInt8;
        case VoxelType::UInt16: return vh::VoxelType::UInt16;
        case VoxelType::Int16: return vh::VoxelType::Int16;
        case VoxelType::Float32: return vh::VoxelType::Float32;
    }
    throw vishist::Error("unknown voxel type");
}

VoxelType from_internal(vh::VoxelType type) {
    switch (type) {
        case vh::VoxelType::UInt8: return VoxelType::UInt8;
        case vh::VoxelType::UInt16: return VoxelType::UInt16;
        case vh::VoxelType::Int16: return VoxelType::Int16;
        case vh::VoxelType::Float32: return VoxelType::Float32;
    }
    throw vishist::Error("unknown voxel type");
}

// Field by field through the table (vishist/histogram_settings.def), each checked by its row before it narrows.
vh::HistogramSettings to_internal(const HistogramSettings& s) {
    vh::HistogramSettings out;
#define VISHIST_SETTING(NAME, ...)                                       \
    {                                                                    \
        const vh::HistogramSetting& row = vh::histogram_setting(#NAME);  \
        const vh::SettingValue value = vh::setting_value(row, s.NAME);            \
        row.check(value);                                                \
        row.set(out, value);                                             \
    }
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
    return out;
}

HistogramSettings from_internal(const vh::HistogramSettings& s) {
    HistogramSettings out;
#define VISHIST_SETTING(NAME, ...)                                       \
    {                                                                    \
        const vh::HistogramSetting& row = vh::histogram_setting(#NAME);  \
        out.NAME = vh::field_value<decltype(out.NAME)>(row, row.get(s));  \
    }
#include <vishist/histogram_settings.def>
#undef VISHIST_SETTING
    return out;
}

vh::RenderSettings to_internal(const RenderSettings& s, std::optional<std::pair<int, int>> size) {
    vh::RenderSettings out;
    out.step = s.step;
    out.ray_spacing = s.ray_spacing;
    out.tf_entries = s.tf_entries;
    out.interpolation = vh::parse_interpolation(s.interpolation);
    out.range = s.range;
    out.size = size;
    out.background = s.background;
    out.shading = s.shading;
    vh::validate(out);
    return out;
}

vh::TransferFunction to_internal(const TransferFunction& tf) {
    vh::TransferFunction out;
    for (const OpacityPoint& p : tf.opacity) out.opacity.push_back({p.x, p.alpha});
    for (const ColorPoint& p : tf.color) out.color.push_back({p.x, p.rgb});
    out.data_space = tf.data_space;
    out.source = tf.source;
    vh::validate(out, tf.source);
    return out;
}

TransferFunction from_internal(const vh::TransferFunction& tf) {
    TransferFunction out;
    for (const vh::OpacityPoint& p : tf.opacity) out.opacity.push_back({p.x, p.alpha});
    for (const vh::ColorPoint& p : tf.color) out.color.push_back({p.x, p.rgb});
    out.data_space = tf.data_space;
    out.source = tf.source;
    return out;
}

vh::View to_internal(const View& view) { return {view.yaw, view.pitch}; }

Histogram from_internal(const vh::ViewHistogram& h) {
    Histogram out;
    out.view = {h.view.yaw, h.view.pitch};
    out.visibility = h.visibility;
    out.visibility_sum = h.visibility_sum;
    out.count = h.count;
    out.ray_opacity_sum = h.ray_opacity_sum;
    out.terminated_rays = h.terminated_rays;
    out.ert_bound = h.ert_bound;
    return out;
}

vh::ViewHistogram to_internal(const Histogram& h) {
    vh::ViewHistogram out;
    out.view = {h.view.yaw, h.view.pitch};
    out.visibility = h.visibility;
    out.visibility_sum = h.visibility_sum;
    out.count = h.count;
    out.ray_opacity_sum = h.ray_opacity_sum;
    out.terminated_rays = h.terminated_rays;
    out.ert_bound = h.ert_bound;
    return out;
}

}  // namespace vishist::detail

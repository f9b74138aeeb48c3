// The public value types: volumes from files or caller memory, devices, TFs, views, distances, goals, result files.
#include <cstring>

#include "api/api_guard.hpp"
#include "api/conversions.hpp"

namespace vishist {

using detail::from_internal;
using detail::guarded;
using detail::to_internal;

std::string to_string(VoxelType type) { return vh::to_string(to_internal(type)); }
VoxelType parse_voxel_type(const std::string& name) {
    return guarded([&] { return from_internal(vh::parse_voxel_type(name)); });
}
std::size_t voxel_size(VoxelType type) { return vh::voxel_size(to_internal(type)); }

std::string to_string(Precision precision) {
    return vh::histogram_setting("precision").rule.choices.at(static_cast<std::size_t>(precision));
}
Precision parse_precision(const std::string& name) {
    return guarded([&] { return static_cast<Precision>(vh::histogram_setting("precision").choice_index(name)); });
}

namespace {

std::shared_ptr<const Volume::Impl> make_impl(vh::Volume volume) {
    vh::validate(volume);
    auto impl = std::make_shared<Volume::Impl>();
    impl->min_max = volume.min_max();
    impl->volume = std::move(volume);
    return impl;
}

std::uint64_t checked_bytes(std::array<std::int64_t, 3> dims, VoxelType type, const std::string& name) {
    std::uint64_t count = 1;
    for (std::int64_t d : dims) {
        if (d < 1) throw vh::InputError(name, "dims must be positive (got " + std::to_string(dims[0]) + " " +
                                                  std::to_string(dims[1]) + " " + std::to_string(dims[2]) + ")");
        count *= static_cast<std::uint64_t>(d);
        if (count * voxel_size(type) > vh::kMaxVolumeBytes) throw vh::InputError(name, "volume is larger than 16 GiB");
    }
    return count * voxel_size(type);
}

}  // namespace

Volume::Volume(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

Volume Volume::load(const std::string& path, const std::optional<RawLayout>& raw) {
    return guarded([&] {
        std::optional<vh::RawLayout> layout;
        if (raw) layout = vh::RawLayout{raw->dims, to_internal(raw->type), raw->spacing, raw->big_endian, raw->byte_skip};
        return Volume(make_impl(vh::read_volume(path, layout)));
    });
}

namespace {

// A caller's volume without its voxels: dims, spacing and type checked, the voxel pointer present.
vh::Volume described_volume(const void* voxels, std::array<std::int64_t, 3> dims, VoxelType type,
                            std::array<double, 3> spacing, const std::string& name) {
    checked_bytes(dims, type, name);
    if (voxels == nullptr) throw vh::InputError(name, "no voxel data");
    vh::Volume v;
    v.path = name;
    v.dims = dims;
    v.spacing = spacing;
    v.type = to_internal(type);
    return v;
}

}  // namespace

Volume Volume::from_memory(const void* voxels, std::array<std::int64_t, 3> dims, VoxelType type,
                           std::array<double, 3> spacing, const std::string& name) {
    return guarded([&] {
        vh::Volume v = described_volume(voxels, dims, type, spacing, name);
        const std::uint64_t bytes = checked_bytes(dims, type, name);
        v.data.resize(bytes);
        std::memcpy(v.data.data(), voxels, bytes);
        return Volume(make_impl(std::move(v)));
    });
}

Volume Volume::borrow(std::shared_ptr<const void> owner, const void* voxels, std::array<std::int64_t, 3> dims,
                      VoxelType type, std::array<double, 3> spacing, const std::string& name) {
    return guarded([&] {
        vh::Volume v = described_volume(voxels, dims, type, spacing, name);
        const std::uint64_t bytes = checked_bytes(dims, type, name);
        v.data = vh::VoxelBuffer::borrow(std::move(owner), static_cast<const std::byte*>(voxels), bytes);
        return Volume(make_impl(std::move(v)));
    });
}

Volume Volume::from_strided(const void* voxels, std::array<std::int64_t, 3> dims,
                            std::array<std::int64_t, 3> strides, VoxelType type, std::array<double, 3> spacing,
                            const std::string& name) {
    return guarded([&] {
        const std::uint64_t bytes = checked_bytes(dims, type, name);
        if (voxels == nullptr) throw vh::InputError(name, "no voxel data");
        const std::size_t size = voxel_size(type);
        vh::Volume v;
        v.path = name;
        v.dims = dims;
        v.spacing = spacing;
        v.type = to_internal(type);
        v.data.resize(bytes);
        const auto* src = static_cast<const std::byte*>(voxels);
        std::byte* dst = v.data.data();
        for (std::int64_t k = 0; k < dims[2]; ++k)
            for (std::int64_t j = 0; j < dims[1]; ++j) {
                const std::byte* row = src + k * strides[2] + j * strides[1];
                if (strides[0] == static_cast<std::int64_t>(size)) {
                    std::memcpy(dst, row, size * dims[0]);
                    dst += size * dims[0];
                } else {
                    for (std::int64_t i = 0; i < dims[0]; ++i, dst += size) std::memcpy(dst, row + i * strides[0], size);
                }
            }
        return Volume(make_impl(std::move(v)));
    });
}

std::array<std::int64_t, 3> Volume::dims() const { return impl_->volume.dims; }
std::array<double, 3> Volume::spacing() const { return impl_->volume.spacing; }
VoxelType Volume::type() const { return from_internal(impl_->volume.type); }
const std::string& Volume::name() const { return impl_->volume.path; }
std::pair<double, double> Volume::min_max() const { return impl_->min_max; }
const void* Volume::data() const { return impl_->volume.data.data(); }
bool Volume::borrowed() const { return impl_->volume.data.borrowed(); }

std::vector<Device> devices() {
    return guarded([] {
        std::vector<Device> out;
        for (const vh::DeviceInfo& d : vh::list_devices())
            out.push_back({d.platform, d.name, d.type, d.version, d.compute_units, d.global_memory, d.local_memory,
                           d.fp64});
        return out;
    });
}

TransferFunction TransferFunction::load(const std::string& path) {
    return guarded([&] { return from_internal(vh::read_transfer_function(path)); });
}

TransferFunction TransferFunction::ramp() { return from_internal(vh::ramp_transfer_function()); }

void TransferFunction::save(const std::string& path) const {
    guarded([&] { vh::write_transfer_function(to_internal(*this), path); });
}

void TransferFunction::validate() const {
    guarded([&] { to_internal(*this); });
}

std::vector<View> view_sweep(int views, double pitch) {
    return guarded([&] {
        std::vector<View> out;
        for (const vh::View& v : vh::view_sweep(views, pitch)) out.push_back({v.yaw, v.pitch});
        return out;
    });
}

double distance(const std::vector<double>& a, const std::vector<double>& b, const std::string& metric) {
    return guarded([&] {
        vh::DistanceOptions options;
        vh::parse_metric(metric, options);
        if (a.size() != b.size())
            throw vh::UsageError("histograms A and B have different bin counts (" + std::to_string(a.size()) + " and " +
                                 std::to_string(b.size()) + ")");
        vh::validate_histogram(a, "histogram A");
        vh::validate_histogram(b, "histogram B");
        return vh::distance(a, b, options);
    });
}

std::vector<double> goal(const std::vector<double>& current, Interval interval, std::optional<double> scale,
                         std::optional<double> add) {
    return guarded([&] {
        if (scale.has_value() == add.has_value()) throw vh::UsageError("goal: give exactly one of scale and add");
        const vh::Interval in{interval.x0, interval.x1};
        vh::validate(in);
        const vh::GoalAmount amount = scale ? vh::GoalAmount{vh::GoalKind::Scale, *scale, {}}
                                            : vh::GoalAmount{vh::GoalKind::Add, *add, {}};
        vh::validate(amount);
        vh::validate_histogram(current, "histogram");
        return vh::make_goal(current, in, amount);
    });
}

namespace {

vh::HistogramRun to_run(const HistogramResult& r, const std::array<std::int64_t, 3>& dims,
                        const std::array<double, 3>& spacing, const std::string& type) {
    vh::HistogramRun run;
    run.volume_path = r.volume;
    run.dims = dims;
    run.spacing = spacing;
    run.voxel_type = type;
    run.range = r.range;
    run.settings = to_internal(r.settings);
    run.image_width = r.image_width;
    run.image_height = r.image_height;
    run.samples_per_ray = r.samples_per_ray;
    run.device = r.device;
    run.tf_source = r.tf_source;
    for (const Histogram& h : r.views) run.views.push_back(to_internal(h));
    return run;
}

}  // namespace

std::string HistogramResult::to_json() const {
    return guarded([&] { return vh::to_json(to_run(*this, volume_dims, volume_spacing, voxel_type)).dump(1) + "\n"; });
}

void HistogramResult::save_json(const std::string& path) const {
    guarded([&] { vh::write_histogram_json(to_run(*this, volume_dims, volume_spacing, voxel_type), path); });
}

void Image::save_png(const std::string& path) const {
    guarded([&] {
        vh::RgbImage image(width, height);
        for (std::size_t p = 0; p < static_cast<std::size_t>(width) * height; ++p)
            for (int c = 0; c < 3; ++c) image.data()[3 * p + c] = rgba[4 * p + c];
        vh::write_png(image, path);
    });
}

void OptimizeResult::save_tf(const std::string& path, const TransferFunction& colors) const {
    guarded([&] {
        vh::TfTable t;
        t.entries = entries;
        t.rows = rows;
        t.row_kind = rows_are == "slice" ? vh::TfRows::PerSlice : vh::TfRows::Single;
        t.alpha = table;
        vh::TransferFunction c;
        if (!colors.color.empty()) c = to_internal(colors);
        vh::write_tf_table_file(t, c, path);
    });
}

}  // namespace vishist

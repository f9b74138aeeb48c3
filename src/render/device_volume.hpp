// The volume on the OpenCL device: uploaded once, its value range scanned once, shared by every kernel over it.
#pragma once
#include <memory>
#include <mutex>
#include <optional>
#include <utility>

#include "cl/cl_runtime.hpp"
#include "core/volume.hpp"
#include "render/brick_grid.hpp"

namespace vh {

// The one owner of a volume's device copy. Consumers (HistogramEngine, VolumeRenderer, slice_counts, and any new
// kernel over the same volume) hold a shared_ptr to it instead of uploading their own. The host Volume and the
// runtime must outlive it, and the Volume's bytes must not change: on a CPU device the buffer is those bytes.
class DeviceVolume {
public:
    DeviceVolume(ClRuntime& runtime, const Volume& volume);
    DeviceVolume(const DeviceVolume&) = delete;
    DeviceVolume& operator=(const DeviceVolume&) = delete;

    ClRuntime& runtime() const { return runtime_; }
    const Volume& volume() const { return volume_; }
    const cl::Buffer& buffer() const { return buffer_; }
    // Minimum and maximum voxel value (the default value range).
    std::pair<double, double> min_max() const { return min_max_; }
    // `range` when given, else min_max().
    std::pair<double, double> value_range(const std::optional<std::pair<double, double>>& range) const {
        return range ? *range : min_max_;
    }
    double upload_ms() const { return upload_ms_; }
    // Whether the device reads the host Volume's bytes in place (CL_MEM_USE_HOST_PTR) instead of its own copy.
    bool uses_host_memory() const { return uses_host_memory_; }
    // The min/max brick grid of bricks of `brick` cells (render/brick_grid.hpp): built on the device on first use,
    // then shared by every launch over this volume (the last size asked for is kept).
    std::shared_ptr<const BrickGrid> brick_grid(int brick) const;

private:
    ClRuntime& runtime_;
    const Volume& volume_;
    std::pair<double, double> min_max_;
    cl::Buffer buffer_;
    double upload_ms_ = 0.0;
    bool uses_host_memory_ = false;
    mutable std::mutex brick_mutex_;
    mutable std::shared_ptr<const BrickGrid> brick_grid_;
};

// Whether a device volume over these bytes can be the bytes themselves: a CPU device or one whose memory is host
// memory (CL_DEVICE_HOST_UNIFIED_MEMORY), and the bytes aligned as the device's buffers are
// (CL_DEVICE_MEM_BASE_ADDR_ALIGN), so that the runtime does not make an aligned copy of its own.
bool can_use_host_memory(const DeviceInfo& device, const void* bytes, std::size_t size);

// A shared device copy of `volume` on `runtime` (the usual way to make one).
std::shared_ptr<const DeviceVolume> upload_volume(ClRuntime& runtime, const Volume& volume);

}  // namespace vh

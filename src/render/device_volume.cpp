// Upload of a volume to the device, once per volume.
#include "render/device_volume.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "cl/device_memory.hpp"

namespace vh {

DeviceVolume::DeviceVolume(ClRuntime& runtime, const Volume& volume)
    : runtime_(runtime), volume_(volume), min_max_(volume.min_max()) {
    check_device_memory(runtime_, "the volume " + volume_.path, volume_.data.size(), volume_.data.size());
    const auto t0 = std::chrono::steady_clock::now();
    // On a CPU device a copy would double the volume's memory (issue 11: peak 3x the volume); the kernels only read.
    uses_host_memory_ = can_use_host_memory(runtime_.info(), volume_.data.data(), volume_.data.size());
    cl_call(runtime_, "clCreateBuffer(volume)", [&] {
        buffer_ = cl::Buffer(runtime_.context(),
                             CL_MEM_READ_ONLY | (uses_host_memory_ ? CL_MEM_USE_HOST_PTR : CL_MEM_COPY_HOST_PTR),
                             volume_.data.size(), const_cast<std::byte*>(volume_.data.data()));
    });
    runtime_.count_volume_upload();
    upload_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool can_use_host_memory(const DeviceInfo& device, const void* bytes, std::size_t size) {
    if (size == 0 || !(device.type == "CPU" || device.host_unified_memory)) return false;
    const std::uint64_t align = std::max<std::uint64_t>(device.base_address_align, 1);
    return reinterpret_cast<std::uintptr_t>(bytes) % align == 0;
}

std::shared_ptr<const BrickGrid> DeviceVolume::brick_grid(int brick) const {
    const std::lock_guard<std::mutex> lock(brick_mutex_);
    if (!brick_grid_ || brick_grid_->brick != brick)
        brick_grid_ = std::make_shared<const BrickGrid>(build_brick_grid(runtime_, volume_, buffer_, brick));
    return brick_grid_;
}

std::shared_ptr<const DeviceVolume> upload_volume(ClRuntime& runtime, const Volume& volume) {
    return std::make_shared<const DeviceVolume>(runtime, volume);
}

}  // namespace vh

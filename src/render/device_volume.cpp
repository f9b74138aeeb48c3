// Upload of a volume to the device, once per volume.
#include "render/device_volume.hpp"

#include <chrono>

namespace vh {

DeviceVolume::DeviceVolume(ClRuntime& runtime, const Volume& volume)
    : runtime_(runtime), volume_(volume), min_max_(volume.min_max()) {
    const auto t0 = std::chrono::steady_clock::now();
    cl_call(runtime_, "clCreateBuffer(volume)", [&] {
        buffer_ = cl::Buffer(runtime_.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, volume_.data.size(),
                             const_cast<std::byte*>(volume_.data.data()));
    });
    runtime_.count_volume_upload();
    upload_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::shared_ptr<const DeviceVolume> upload_volume(ClRuntime& runtime, const Volume& volume) {
    return std::make_shared<const DeviceVolume>(runtime, volume);
}

}  // namespace vh

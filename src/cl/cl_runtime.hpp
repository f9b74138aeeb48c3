// The OpenCL device, context and queue vishist runs on, and program building from the embedded kernels.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CL/opencl.hpp>

namespace vh {

struct DeviceInfo {
    std::string platform;
    std::string name;
    std::string type;      // "CPU", "GPU", ...
    std::string version;
    int compute_units = 0;
    std::uint64_t global_memory = 0;
    std::uint64_t max_allocation = 0;  // CL_DEVICE_MAX_MEM_ALLOC_SIZE (both capped by $VISHIST_DEVICE_MEMORY_LIMIT)
    std::uint64_t local_memory = 0;
    bool fp64 = false;
    bool int64_atomics = false;
    bool host_unified_memory = false;        // CL_DEVICE_HOST_UNIFIED_MEMORY: device memory is host memory
    std::uint64_t base_address_align = 0;    // CL_DEVICE_MEM_BASE_ADDR_ALIGN, in bytes
};

// Every device of every platform (empty when no OpenCL platform is installed).
std::vector<DeviceInfo> list_devices();

class ClRuntime {
public:
    // Picks the first device whose "platform: name" contains `device_filter` (case-insensitive), else the first
    // GPU, else the first device. Throws Error when there is no OpenCL device or none matches. Without a filter,
    // `local_slot` (an MPI rank's rank on its machine) picks the (local_slot mod n)-th of the n GPUs (else devices).
    explicit ClRuntime(const std::optional<std::string>& device_filter = std::nullopt, std::size_t local_slot = 0);

    const cl::Context& context() const { return context_; }
    const cl::Device& device() const { return device_; }
    cl::CommandQueue& queue() { return queue_; }
    const DeviceInfo& info() const { return info_; }
    // "platform: device" for messages and JSON.
    std::string description() const { return info_.platform + ": " + info_.name; }

    // Builds (or takes from the in-process cache) a program from kernels/<file> with build options `options`.
    // Each `#include "x.h"` of a kernel file is inlined. The build log is part of the error on failure.
    cl::Program program(const std::string& file, const std::string& options);

    // Volumes uploaded to this device (DeviceVolume counts each upload), so tests can check "uploaded once".
    std::uint64_t volume_uploads() const { return volume_uploads_; }
    void count_volume_upload() { ++volume_uploads_; }

private:
    cl::Device device_;
    cl::Context context_;
    cl::CommandQueue queue_;
    DeviceInfo info_;
    std::vector<std::pair<std::string, cl::Program>> programs_;
    std::uint64_t volume_uploads_ = 0;
};

// Source of a kernel file: from $VISHIST_KERNEL_DIR when set (development), else the copy embedded at build time.
std::string kernel_source(const std::string& file);

// `source` with each `#include "name"` replaced by lookup(name), itself inlined the same way (headers carry include
// guards, so a header included twice compiles once), so a program builds without include paths wherever the binary
// runs. Throws Error past 8 levels of nesting (an include cycle).
std::string inline_kernel_includes(const std::string& source,
                                   const std::function<std::string(const std::string&)>& lookup, int depth = 0);

// Wraps a cl:: call: a cl::Error becomes a ClError naming `call` and the device.
template <typename F>
auto cl_call(const ClRuntime& runtime, const char* call, F&& f) -> decltype(f());

}  // namespace vh

#include "cl/cl_runtime_inl.hpp"

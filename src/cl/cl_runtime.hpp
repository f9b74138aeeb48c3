// The OpenCL device, context and queue vishist runs on, and program building from the embedded kernels.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CL/opencl.hpp>

#include "cl/program_binary_cache.hpp"
#include "cl/program_build_policy.hpp"

namespace vh {

// How the programs of a runtime were obtained (tests check which path ran).
struct ProgramBuildCounts {
    int in_process = 0;  // built from source in this process
    int from_cache = 0;  // loaded from the program binary cache
    int from_child = 0;  // built by a child process
};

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
    // The build policy decides where a program not built yet in this process comes from: the program binary cache,
    // a child process, else a build here (always the last resort, so a failing cache or child never fails a build).
    cl::Program program(const std::string& file, const std::string& options);

    void set_build_policy(ProgramBuildPolicy policy) { policy_ = std::move(policy); }
    const ProgramBuildPolicy& build_policy() const { return policy_; }
    const ProgramBuildCounts& build_counts() const { return build_counts_; }
    // The platform, device and driver with their versions: what a program binary is valid for.
    std::string device_identity() const;

    // Volumes uploaded to this device (DeviceVolume counts each upload), so tests can check "uploaded once".
    std::uint64_t volume_uploads() const { return volume_uploads_; }
    void count_volume_upload() { ++volume_uploads_; }

private:
    cl::Device device_;
    cl::Context context_;
    cl::CommandQueue queue_;
    DeviceInfo info_;
    cl::Program obtain_program(const std::string& file, const std::string& options, const std::string& source);

    std::vector<std::pair<std::string, cl::Program>> programs_;
    std::uint64_t volume_uploads_ = 0;
    ProgramBuildPolicy policy_;
    ProgramBuildCounts build_counts_;
};

// `source` built with `options` on the runtime's device; a failure throws ClError with the build log (`what` names
// the program in the message).
cl::Program build_program_source(const ClRuntime& runtime, const std::string& source, const std::string& options,
                                 const std::string& what);

// The device binary of a built program (CL_PROGRAM_BINARIES); empty when the driver gives none.
ProgramBinary program_binary(const ClRuntime& runtime, const cl::Program& program);

// A program from a binary of program_binary, built with `options`; nullopt when the driver refuses the binary.
std::optional<cl::Program> program_from_binary(const ClRuntime& runtime, const ProgramBinary& binary,
                                               const std::string& options);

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

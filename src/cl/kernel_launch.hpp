// One launch of a named kernel: its arguments set in one typed call, its ranges from KernelConfig, timing, and
// errors that name the kernel and the device. Buffers of host vectors go through the helpers below.
#pragma once
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "cl/cl_runtime.hpp"
#include "cl/kernel_config.hpp"

namespace vh {

// A __local buffer argument of `bytes` bytes.
struct LocalMemory {
    std::size_t bytes;
};

// Local buffers rounded up to whole 4 KiB pages: on CPU devices the local histograms of work-groups running on
// different cores would otherwise share cache lines, and every flush would bounce them between the cores.
inline std::size_t page_padded(std::size_t bytes) { return (bytes + 4095) / 4096 * 4096; }

class KernelLaunch {
public:
    // Creates kernel `name` of `program`; throws ClError naming the kernel and the device.
    KernelLaunch(ClRuntime& runtime, const cl::Program& program, std::string name);

    // Sets every argument in the kernel's order: cl::Buffer, LocalMemory, or a trivially copyable value (a launch
    // struct such as VhLaunch, or a scalar) passed by value.
    template <typename... Args>
    KernelLaunch& args(const Args&... values) {
        cl_uint index = 0;
        (set(index++, values), ...);
        return *this;
    }

    // Enqueues the kernel over `range` and waits for it; returns the milliseconds from enqueue to completion.
    // Both throw vh::Error, before enqueueing, when the kernel's local memory (its __local variables and the
    // LocalMemory arguments) exceeds the device's: some drivers (PoCL) abort the process instead of failing the call.
    double run(const LaunchRange& range);
    // Enqueues the kernel over `range` without waiting (the caller waits once for several launches and reads).
    void enqueue(const LaunchRange& range);

    const std::string& name() const { return name_; }

private:
    void set(cl_uint index, const cl::Buffer& buffer);
    void set(cl_uint index, const LocalMemory& local);
    void set_bytes(cl_uint index, std::size_t size, const void* value);
    template <typename T>
    void set(cl_uint index, const T& value) {
        static_assert(std::is_trivially_copyable_v<T>, "kernel arguments by value must be trivially copyable");
        set_bytes(index, sizeof(T), &value);
    }

    void check_local_memory() const;

    ClRuntime& runtime_;
    std::string name_;
    cl::Kernel kernel_;
    std::vector<std::size_t> local_argument_bytes_;  // per argument index; 0 where the argument is not __local
};

// A read-only device copy of `values` (at least one element is allocated); `what` names it in errors.
cl::Buffer input_buffer(ClRuntime& runtime, const void* data, std::size_t bytes, const char* what);
template <typename T>
cl::Buffer input_buffer(ClRuntime& runtime, const std::vector<T>& values, const char* what) {
    return input_buffer(runtime, values.data(), values.size() * sizeof(T), what);
}
template <typename T>
cl::Buffer input_value(ClRuntime& runtime, const T& value, const char* what) {
    return input_buffer(runtime, &value, sizeof(T), what);
}
// A read-write device buffer of `bytes` bytes, zero-filled.
cl::Buffer zeroed_buffer(ClRuntime& runtime, std::size_t bytes, const char* what);
// An uninitialised read-write (or write-only) device buffer.
cl::Buffer output_buffer(ClRuntime& runtime, std::size_t bytes, const char* what);
// Reads `count` elements of `buffer` back (blocking).
void read_buffer(ClRuntime& runtime, const cl::Buffer& buffer, void* out, std::size_t bytes, const char* what);
template <typename T>
std::vector<T> read_buffer(ClRuntime& runtime, const cl::Buffer& buffer, std::size_t count, const char* what) {
    std::vector<T> out(count);
    if (count) read_buffer(runtime, buffer, out.data(), count * sizeof(T), what);
    return out;
}

}  // namespace vh

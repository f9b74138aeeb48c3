// Kernel launches and device buffers with errors naming the kernel (or buffer) and the device.
#include "cl/kernel_launch.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace vh {

namespace {

cl::NDRange nd_range(const std::array<std::size_t, 3>& size, int dimensions) {
    if (dimensions == 1) return cl::NDRange(size[0]);
    if (dimensions == 2) return cl::NDRange(size[0], size[1]);
    return cl::NDRange(size[0], size[1], size[2]);
}

}  // namespace

KernelLaunch::KernelLaunch(ClRuntime& runtime, const cl::Program& program, std::string name)
    : runtime_(runtime), name_(std::move(name)) {
    cl_call(runtime_, ("clCreateKernel(" + name_ + ")").c_str(), [&] { kernel_ = cl::Kernel(program, name_.c_str()); });
}

void KernelLaunch::set(cl_uint index, const cl::Buffer& buffer) {
    const std::string call = "clSetKernelArg(" + name_ + ", " + std::to_string(index) + ")";
    cl_call(runtime_, call.c_str(), [&] { kernel_.setArg(index, buffer); });
}

void KernelLaunch::set(cl_uint index, const LocalMemory& local) {
    const std::string call = "clSetKernelArg(" + name_ + ", " + std::to_string(index) + ")";
    cl_call(runtime_, call.c_str(), [&] { kernel_.setArg(index, cl::Local(local.bytes)); });
    if (local_argument_bytes_.size() <= index) local_argument_bytes_.resize(index + 1, 0);
    local_argument_bytes_[index] = local.bytes;
}

void KernelLaunch::set_bytes(cl_uint index, std::size_t size, const void* value) {
    const std::string call = "clSetKernelArg(" + name_ + ", " + std::to_string(index) + ")";
    cl_call(runtime_, call.c_str(), [&] { kernel_.setArg(index, size, value); });
}

void KernelLaunch::check_local_memory() const {
    std::size_t arguments = 0;
    for (const std::size_t bytes : local_argument_bytes_) arguments += bytes;
    cl_ulong reported = 0;
    const std::string call = "clGetKernelWorkGroupInfo(" + name_ + ", CL_KERNEL_LOCAL_MEM_SIZE)";
    cl_call(runtime_, call.c_str(),
            [&] { reported = kernel_.getWorkGroupInfo<CL_KERNEL_LOCAL_MEM_SIZE>(runtime_.device()); });
    // The reported size should include the __local arguments; not every driver adds them, so take the larger.
    const std::uint64_t needed = std::max<std::uint64_t>(reported, arguments);
    const std::uint64_t available = runtime_.info().local_memory;
    if (needed <= available) return;
    throw Error("kernel " + name_ + " needs " + std::to_string((needed + 1023) / 1024) +
                " KiB of local memory per work-group and " + runtime_.description() + " has " +
                std::to_string(available / 1024) + " KiB (the histogram bins take most of it: use fewer bins)");
}

double KernelLaunch::run(const LaunchRange& range) {
    const auto t0 = std::chrono::steady_clock::now();
    enqueue(range);
    const std::string call = "clFinish(" + name_ + ")";
    cl_call(runtime_, call.c_str(), [&] { runtime_.queue().finish(); });
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void KernelLaunch::enqueue(const LaunchRange& range) {
    check_local_memory();
    const std::string call = "clEnqueueNDRangeKernel(" + name_ + ")";
    cl_call(runtime_, call.c_str(), [&] {
        const bool offset = range.offset != std::array<std::size_t, 3>{0, 0, 0};
        runtime_.queue().enqueueNDRangeKernel(kernel_, offset ? nd_range(range.offset, range.dimensions) : cl::NullRange,
                                              nd_range(range.global, range.dimensions),
                                              nd_range(range.local, range.dimensions));
    });
}

cl::Buffer input_buffer(ClRuntime& runtime, const void* data, std::size_t bytes, const char* what) {
    cl::Buffer buffer;
    const std::string call = std::string("clCreateBuffer(") + what + ")";
    cl_call(runtime, call.c_str(), [&] {
        buffer = bytes ? cl::Buffer(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, bytes, const_cast<void*>(data))
                       : cl::Buffer(runtime.context(), CL_MEM_READ_ONLY, 1);
    });
    return buffer;
}

cl::Buffer zeroed_buffer(ClRuntime& runtime, std::size_t bytes, const char* what) {
    cl::Buffer buffer = output_buffer(runtime, bytes, what);
    const std::string call = std::string("clEnqueueFillBuffer(") + what + ")";
    if (bytes) cl_call(runtime, call.c_str(), [&] { runtime.queue().enqueueFillBuffer(buffer, cl_uchar{0}, 0, bytes); });
    return buffer;
}

cl::Buffer output_buffer(ClRuntime& runtime, std::size_t bytes, const char* what) {
    cl::Buffer buffer;
    const std::string call = std::string("clCreateBuffer(") + what + ")";
    cl_call(runtime, call.c_str(), [&] { buffer = cl::Buffer(runtime.context(), CL_MEM_READ_WRITE, bytes ? bytes : 1); });
    return buffer;
}

void read_buffer(ClRuntime& runtime, const cl::Buffer& buffer, void* out, std::size_t bytes, const char* what) {
    const std::string call = std::string("clEnqueueReadBuffer(") + what + ")";
    cl_call(runtime, call.c_str(), [&] { runtime.queue().enqueueReadBuffer(buffer, CL_TRUE, 0, bytes, out); });
}

}  // namespace vh


// Device selection, context/queue creation and program building for vishist's OpenCL kernels.
#include "cl/cl_runtime.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "cl/cl_error.hpp"
#include "cl/device_memory.hpp"
#include "cl/program_build_child.hpp"
#include "core/error.hpp"

namespace vh::embedded {
const std::map<std::string, std::string>& kernel_sources();
}

namespace vh {

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

std::string device_type_name(cl_device_type type) {
    if (type & CL_DEVICE_TYPE_GPU) return "GPU";
    if (type & CL_DEVICE_TYPE_CPU) return "CPU";
    if (type & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
    return "other";
}

DeviceInfo describe(const cl::Platform& platform, const cl::Device& device) {
    DeviceInfo info;
    info.platform = platform.getInfo<CL_PLATFORM_NAME>();
    info.name = device.getInfo<CL_DEVICE_NAME>();
    info.type = device_type_name(device.getInfo<CL_DEVICE_TYPE>());
    info.version = device.getInfo<CL_DEVICE_VERSION>();
    info.compute_units = static_cast<int>(device.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>());
    info.global_memory = device.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
    info.max_allocation = device.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>();
    info.local_memory = device.getInfo<CL_DEVICE_LOCAL_MEM_SIZE>();
    apply_memory_limit(info);
    const std::string ext = device.getInfo<CL_DEVICE_EXTENSIONS>();
    info.fp64 = ext.find("cl_khr_fp64") != std::string::npos;
    info.int64_atomics = ext.find("cl_khr_int64_base_atomics") != std::string::npos;
    info.host_unified_memory = device.getInfo<CL_DEVICE_HOST_UNIFIED_MEMORY>() == CL_TRUE;
    info.base_address_align = device.getInfo<CL_DEVICE_MEM_BASE_ADDR_ALIGN>() / 8;
    return info;
}

std::vector<std::pair<cl::Platform, cl::Device>> all_devices() {
    std::vector<std::pair<cl::Platform, cl::Device>> out;
    std::vector<cl::Platform> platforms;
    try {
        cl::Platform::get(&platforms);
    } catch (const cl::Error&) {
        return out;  // CL_PLATFORM_NOT_FOUND_KHR: no ICD installed
    }
    for (const auto& platform : platforms) {
        std::vector<cl::Device> devices;
        try {
            platform.getDevices(CL_DEVICE_TYPE_ALL, &devices);
        } catch (const cl::Error&) {
            continue;
        }
        for (const auto& d : devices) out.emplace_back(platform, d);
    }
    return out;
}

// The build log on one line (the CLI prints one line per error): runs of white space, newlines included, become one
// space.
std::string one_line(const std::string& text) {
    std::string out;
    for (const char c : text) {
        const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
        if (space && (out.empty() || out.back() == ' ')) continue;
        out += space ? ' ' : c;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out.empty() ? "(empty)" : out;
}

// Why a build fails under `ulimit -f`: PoCL writes every program it compiles (the kernel library it links) to files,
// so a file-size limit below those files fails the build itself, with a log that does not say so.
std::string file_size_limit_note() {
    rlimit limit{};
    if (::getrlimit(RLIMIT_FSIZE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) return "";
    return " under a file-size limit of " + std::to_string(limit.rlim_cur / 1024) +
           " KiB (ulimit -f; the OpenCL compiler writes the programs it builds to files: raise the limit)";
}

}  // namespace

std::vector<DeviceInfo> list_devices() {
    std::vector<DeviceInfo> out;
    for (const auto& [platform, device] : all_devices()) out.push_back(describe(platform, device));
    return out;
}

ClRuntime::ClRuntime(const std::optional<std::string>& device_filter, std::size_t local_slot) {
    const auto devices = all_devices();
    if (devices.empty())
        throw Error("no OpenCL device found (install an OpenCL driver, e.g. `apt-get install pocl-opencl-icd`)");
    std::optional<std::size_t> chosen;
    if (device_filter) {
        for (std::size_t i = 0; i < devices.size() && !chosen; ++i) {
            const DeviceInfo info = describe(devices[i].first, devices[i].second);
            if (lower(info.platform + ": " + info.name).find(lower(*device_filter)) != std::string::npos) chosen = i;
        }
        if (!chosen) throw UsageError("no OpenCL device matches --device '" + *device_filter + "' (see `vishist devices`)");
    } else {
        std::vector<std::size_t> gpus;
        for (std::size_t i = 0; i < devices.size(); ++i)
            if (devices[i].second.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_GPU) gpus.push_back(i);
        chosen = gpus.empty() ? local_slot % devices.size() : gpus[local_slot % gpus.size()];
    }
    device_ = devices[*chosen].second;
    info_ = describe(devices[*chosen].first, device_);
    if (!info_.int64_atomics)
        throw Error("OpenCL device " + description() + " lacks cl_khr_int64_base_atomics, which the kernels need");
    cl_call(*this, "clCreateContext", [&] { context_ = cl::Context(device_); });
    cl_call(*this, "clCreateCommandQueue", [&] { queue_ = cl::CommandQueue(context_, device_); });
}

std::string kernel_source(const std::string& file) {
    if (const char* dir = std::getenv("VISHIST_KERNEL_DIR"); dir && *dir) {
        const std::string path = std::string(dir) + "/" + file;
        std::ifstream in(path, std::ios::binary);
        if (!in) throw InputError(path, "cannot read kernel source (VISHIST_KERNEL_DIR is set)");
        std::ostringstream text;
        text << in.rdbuf();
        return text.str();
    }
    const auto& sources = embedded::kernel_sources();
    const auto it = sources.find(file);
    if (it == sources.end()) throw Error("kernel source '" + file + "' is not embedded in this build");
    return it->second;
}

std::string inline_kernel_includes(const std::string& source,
                                   const std::function<std::string(const std::string&)>& lookup, int depth) {
    if (depth > 8) throw Error("kernel includes nest deeper than 8 levels");
    std::string out = source;
    const std::string directive = "#include \"";
    for (std::size_t at = out.find(directive); at != std::string::npos; at = out.find(directive, at)) {
        const std::size_t name_end = out.find('"', at + directive.size());
        if (name_end == std::string::npos) break;
        const std::string name = out.substr(at + directive.size(), name_end - at - directive.size());
        const std::string text = inline_kernel_includes(lookup(name), lookup, depth + 1);
        out.replace(at, name_end + 1 - at, text);
        at += text.size();
    }
    return out;
}

cl::Program build_program_source(const ClRuntime& runtime, const std::string& source, const std::string& options,
                                 const std::string& what) {
    cl::Program program;
    cl_call(runtime, "clCreateProgramWithSource", [&] { program = cl::Program(runtime.context(), source); });
    try {
        program.build(std::vector<cl::Device>{runtime.device()}, options.c_str());
    } catch (const cl::Error& e) {
        std::string log;
        try {
            log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(runtime.device());
        } catch (const cl::Error&) {
            log = "(no build log)";
        }
        throw ClError("clBuildProgram(" + what + ", \"" + options + "\")" + file_size_limit_note() +
                          ": build log: " + one_line(log),
                      e.err(), runtime.description());
    }
    return program;
}

ProgramBinary program_binary(const ClRuntime& runtime, const cl::Program& program) {
    std::vector<ProgramBinary> binaries;
    cl_call(runtime, "clGetProgramInfo(CL_PROGRAM_BINARIES)", [&] { binaries = program.getInfo<CL_PROGRAM_BINARIES>(); });
    return binaries.size() == 1 ? binaries.front() : ProgramBinary{};
}

std::optional<cl::Program> program_from_binary(const ClRuntime& runtime, const ProgramBinary& binary,
                                               const std::string& options) {
    try {
        cl::Program program(runtime.context(), std::vector<cl::Device>{runtime.device()}, cl::Program::Binaries{binary});
        program.build(std::vector<cl::Device>{runtime.device()}, options.c_str());
        return program;
    } catch (const cl::Error&) {
        return std::nullopt;  // CL_INVALID_BINARY or a failed build: the caller builds from source, which reports
    }
}

std::string ClRuntime::device_identity() const {
    const cl::Platform platform(device_.getInfo<CL_DEVICE_PLATFORM>());
    return info_.platform + " (" + platform.getInfo<CL_PLATFORM_VERSION>() + "): " + info_.name + " (" + info_.version +
           ", driver " + device_.getInfo<CL_DRIVER_VERSION>() + ")";
}

cl::Program ClRuntime::obtain_program(const std::string& file, const std::string& options, const std::string& source) {
    std::optional<ProgramBinaryCache> cache;
    std::string cache_key;
    if (policy_.cache_dir) {
        cache.emplace(*policy_.cache_dir, policy_.cache_max_bytes);
        // The work-group functions a binary carries are part of what it is (a changed list is a miss).
        cache_key = program_cache_key(device_identity() + "\nwork-groups: " + pocl_binary_specializations(file), options,
                                      source);
        if (const std::optional<ProgramBinary> binary = cache->load(cache_key)) {
            if (std::optional<cl::Program> program = program_from_binary(*this, *binary, options)) {
                ++build_counts_.from_cache;
                return *program;
            }
            cache->remove(cache_key);  // refused by the driver: rebuilt below and stored again
        }
    }
    if (policy_.child_executable) {
        if (const std::optional<ProgramBinary> binary =
                build_program_in_child(*policy_.child_executable, description(), options,
                                       pocl_binary_specializations(file), source)) {
            if (std::optional<cl::Program> program = program_from_binary(*this, *binary, options)) {
                if (cache) cache->store(cache_key, *binary);
                ++build_counts_.from_child;
                return *program;
            }
        }
    }
    // As without a policy. Nothing is stored: PoCL writes a binary only after compiling every kernel's generic
    // work-group function as well, time and compiler memory spent in this process (docs/performance.md).
    cl::Program program = build_program_source(*this, source, options, file);
    ++build_counts_.in_process;
    return program;
}

cl::Program ClRuntime::program(const std::string& file, const std::string& options) {
    const std::string key = file + "|" + options;
    for (const auto& [k, p] : programs_)
        if (k == key) return p;
    const std::string source = inline_kernel_includes(kernel_source(file), kernel_source);
    cl::Program program = obtain_program(file, options, source);
    programs_.emplace_back(key, program);
    return program;
}

}  // namespace vh

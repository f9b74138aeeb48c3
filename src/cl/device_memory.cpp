// Device memory limits (see device_memory.hpp).
#include "cl/device_memory.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "cl/cl_runtime.hpp"
#include "core/error.hpp"
#include "core/checked_number.hpp"

namespace vh {

namespace {

constexpr const char* kLimitVariable = "VISHIST_DEVICE_MEMORY_LIMIT";
constexpr const char* kLocalLimitVariable = "VISHIST_DEVICE_LOCAL_MEMORY_LIMIT";

std::string mib(std::uint64_t bytes) {
    const double m = static_cast<double>(bytes) / (1024.0 * 1024.0);
    char text[64];
    std::snprintf(text, sizeof text, m >= 10 ? "%.0f MiB" : "%.2f MiB", m);
    return std::to_string(bytes) + " bytes (" + text + ")";
}

// The bytes of a limit variable (a number, or with a K, M or G suffix); nothing when it is unset or empty.
std::optional<std::uint64_t> limit_of(const char* variable) {
    const char* text = std::getenv(variable);
    if (!text || !*text) return std::nullopt;
    std::string s(text);
    std::uint64_t scale = 1;
    const char suffix = static_cast<char>(std::toupper(static_cast<unsigned char>(s.back())));
    if (suffix == 'K' || suffix == 'M' || suffix == 'G') {
        scale = suffix == 'K' ? 1024 : suffix == 'M' ? 1024 * 1024 : 1024ull * 1024 * 1024;
        s.pop_back();
    }
    char* end = nullptr;
    const double value = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size())
        throw UsageError(std::string(variable) + " is '" + text + "', not a number of bytes (e.g. 64M)");
    return checked_integer<std::uint64_t>(value * static_cast<double>(scale), variable, "limit in bytes", 1,
                                          std::uint64_t{1} << 60);
}

}  // namespace

void apply_memory_limit(DeviceInfo& info) {
    if (const auto limit = limit_of(kLimitVariable)) {
        info.max_allocation = std::min(info.max_allocation, *limit);
        info.global_memory = std::min(info.global_memory, *limit);
    }
    if (const auto limit = limit_of(kLocalLimitVariable)) info.local_memory = std::min(info.local_memory, *limit);
}

void check_device_memory(const ClRuntime& runtime, const std::string& what, std::uint64_t bytes,
                         std::uint64_t total_bytes) {
    const DeviceInfo& info = runtime.info();
    const std::string advice =
        ": use a device with more memory (--device, see `vishist devices`), a smaller volume (crop or downsample it), "
        "or, for per-ray buffers, a larger --ray-spacing";
    if (bytes > info.max_allocation)
        throw Error(what + " needs one device buffer of " + mib(bytes) + ", more than the largest allocation of " +
                    runtime.description() + ", " + mib(info.max_allocation) + advice);
    if (total_bytes > info.global_memory)
        throw Error(what + " needs " + mib(total_bytes) + " of device memory at once, more than the " +
                    mib(info.global_memory) + " of " + runtime.description() + advice);
}

}  // namespace vh

// Device memory limits: checking a buffer against the device's largest allocation and global memory before upload.
#pragma once
#include <cstdint>
#include <string>

namespace vh {

struct DeviceInfo;
class ClRuntime;

// Caps info.max_allocation and info.global_memory at $VISHIST_DEVICE_MEMORY_LIMIT, and info.local_memory (per
// work-group) at $VISHIST_DEVICE_LOCAL_MEMORY_LIMIT, when they are set (bytes, or with a K, M or G suffix, powers of
// 1024): to test the limits on a large device, or to keep vishist within a budget. A malformed value throws
// UsageError naming the variable.
void apply_memory_limit(DeviceInfo& info);

// Throws Error before anything is allocated when one buffer of `bytes` exceeds the device's largest allocation,
// or `total_bytes` (every buffer the computation holds at once) exceeds its global memory. The message names
// `what`, the sizes, the device and what to do.
void check_device_memory(const ClRuntime& runtime, const std::string& what, std::uint64_t bytes,
                         std::uint64_t total_bytes);

}  // namespace vh

// The session's per-view run caches: one engine per recently used view over the session's one device volume.
#pragma once
#include <list>
#include <memory>
#include <utility>

#include "api/core_includes.hpp"

namespace vishist::detail {

class RunCachePool {
public:
    // At most `capacity` views and `byte_budget` device bytes of caches (HistogramEngine::cached_device_bytes).
    RunCachePool(std::shared_ptr<const vh::DeviceVolume> volume, vh::KernelConfig config, std::size_t capacity,
                 std::uint64_t byte_budget);
    // The engine holding `view`'s run cache (created on first use; the least recently used is dropped at capacity).
    vh::HistogramEngine& engine_for(const vh::View& view);
    // Drops the least recently used views until the pool fits its byte budget (the most recent one always stays).
    void trim();
    std::size_t size() const { return engines_.size(); }
    std::uint64_t bytes() const;

private:
    std::shared_ptr<const vh::DeviceVolume> volume_;
    vh::KernelConfig config_;
    std::size_t capacity_;
    std::uint64_t byte_budget_;
    std::list<std::pair<std::pair<double, double>, std::unique_ptr<vh::HistogramEngine>>> engines_;  // most recent first
};

}  // namespace vishist::detail

// Per-view engines for the run caches (sharing one device volume), least recently used dropped first.
#include "api/run_cache_pool.hpp"

namespace vishist::detail {

RunCachePool::RunCachePool(std::shared_ptr<const vh::DeviceVolume> volume, vh::KernelConfig config,
                           std::size_t capacity, std::uint64_t byte_budget)
    : volume_(std::move(volume)), config_(config), capacity_(capacity), byte_budget_(byte_budget) {}

std::uint64_t RunCachePool::bytes() const {
    std::uint64_t total = 0;
    for (const auto& entry : engines_) total += entry.second->cached_device_bytes();
    return total;
}

void RunCachePool::trim() {
    while (engines_.size() > 1 && bytes() > byte_budget_) engines_.pop_back();
}

vh::HistogramEngine& RunCachePool::engine_for(const vh::View& view) {
    const std::pair<double, double> key{view.yaw, view.pitch};
    for (auto it = engines_.begin(); it != engines_.end(); ++it)
        if (it->first == key) {
            engines_.splice(engines_.begin(), engines_, it);
            return *engines_.front().second;
        }
    if (engines_.size() >= capacity_) engines_.pop_back();
    engines_.emplace_front(key, std::make_unique<vh::HistogramEngine>(volume_, config_));
    return *engines_.front().second;
}

}  // namespace vishist::detail

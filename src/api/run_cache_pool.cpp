// Per-view engines for the run caches, least recently used dropped first.
#include "api/run_cache_pool.hpp"

namespace vishist::detail {

RunCachePool::RunCachePool(vh::ClRuntime& runtime, const vh::Volume& volume, vh::KernelConfig config,
                           std::size_t capacity)
    : runtime_(runtime), volume_(volume), config_(config), capacity_(capacity) {}

vh::HistogramEngine& RunCachePool::engine_for(const vh::View& view) {
    const std::pair<double, double> key{view.yaw, view.pitch};
    for (auto it = engines_.begin(); it != engines_.end(); ++it)
        if (it->first == key) {
            engines_.splice(engines_.begin(), engines_, it);
            return *engines_.front().second;
        }
    if (engines_.size() >= capacity_) engines_.pop_back();
    engines_.emplace_front(key, std::make_unique<vh::HistogramEngine>(runtime_, volume_, config_));
    return *engines_.front().second;
}

}  // namespace vishist::detail

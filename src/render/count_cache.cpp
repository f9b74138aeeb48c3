// The count cache of HistogramEngine: TF-independent counts keyed by everything that places and classifies samples.
#include "render/count_cache.hpp"

#include <algorithm>
#include <cstring>

#include "render/visibility.hpp"

namespace vh {

namespace {

bool same_bytes(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

bool same_key(const CountCache::Key& a, const CountCache::Key& b) {
    return a.interpolation == b.interpolation && a.double_accumulation == b.double_accumulation &&
           a.views.size() == b.views.size() && same_bytes(&a.launch, &b.launch, sizeof(VhLaunch)) &&
           same_bytes(a.views.data(), b.views.data(), a.views.size() * sizeof(VhView));
}

}  // namespace

CountCache::Key CountCache::key_of(const VisibilityInputs& inputs, Interpolation interpolation,
                                   bool double_accumulation) {
    Key key;
    key.views = inputs.views;
    std::memset(&key.launch, 0, sizeof(VhLaunch));  // padding too: keys compare as bytes
    key.launch = inputs.launch;
    key.launch.tf_rows = 0;
    key.launch.tf_row_kind = 0;
    key.launch.ert = 0.0f;
    key.interpolation = interpolation;
    key.double_accumulation = double_accumulation;
    return key;
}

const std::vector<std::uint64_t>* CountCache::find(const Key& key) const {
    for (const Entry& e : entries_)
        if (same_key(e.key, key)) return &e.counts;
    return nullptr;
}

void CountCache::store(Key key, std::vector<std::uint64_t> counts) {
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return same_key(e.key, key); }),
                   entries_.end());
    entries_.push_back({std::move(key), std::move(counts)});
    while (entries_.size() > capacity) entries_.pop_front();
}

std::size_t CountCache::bytes() const {
    std::size_t total = 0;
    for (const Entry& e : entries_)
        total += sizeof(Entry) + e.key.views.size() * sizeof(VhView) + e.counts.size() * sizeof(std::uint64_t);
    return total;
}

}  // namespace vh

// The count cache: the sample counts C_b of a launch are TF-independent, so they are kept per (views, sampling
// settings, bins, interpolation) and reused for every TF of those (docs/performance.md, "Adaptive marching").
#pragma once
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "core/histogram_types.hpp"
#include "vh_types.h"

namespace vh {

struct VisibilityInputs;

class CountCache {
public:
    // What the counts of a launch depend on: its views (geometry), the launch with its TF-dependent fields (TF rows
    // and their kind, ert) cleared, the interpolation and the accumulation precision (float kernels place samples
    // in float).
    struct Key {
        std::vector<VhView> views;
        VhLaunch launch{};
        Interpolation interpolation = Interpolation::Trilinear;
        bool double_accumulation = true;
    };
    static Key key_of(const VisibilityInputs& inputs, Interpolation interpolation, bool double_accumulation);

    // The counts (views x bins) stored for `key`, or null.
    const std::vector<std::uint64_t>* find(const Key& key) const;
    // Stores counts for `key` (replacing an equal key's), dropping the oldest entry beyond `capacity` entries.
    void store(Key key, std::vector<std::uint64_t> counts);
    void clear() { entries_.clear(); }

    std::size_t size() const { return entries_.size(); }
    // Host memory the entries take (keys and counts).
    std::size_t bytes() const;

    static constexpr std::size_t capacity = 16;

private:
    struct Entry {
        Key key;
        std::vector<std::uint64_t> counts;
    };
    std::deque<Entry> entries_;
};

}  // namespace vh

// The layered test scene of the search tests: three slabs along z whose values are 0, 0.5 and 1 of the range.
#pragma once
#include "core/volume.hpp"
#include "core/histogram_types.hpp"
#include "search/goal.hpp"
#include "support/test_support.hpp"
#include "tf/transfer_function.hpp"

namespace vh::test {

// 8 x 8 x 60 voxels: z in [0,20) value 40 (layer A), [20,40) value 128 (B), [40,60) value 216 (C); the range is
// [40, 216], so A, B, C have x = 0, 0.5, 1: bins 0, 4, 7 of 8 and entries 0, 8, 15 of 16.
inline Volume layered_volume() {
    Volume v = constant_volume({8, 8, 60}, 40.0);
    for (std::int64_t z = 20; z < 60; ++z)
        for (std::int64_t i = 0; i < 64; ++i)
            v.data[static_cast<std::size_t>(z * 64 + i)] = std::byte{static_cast<unsigned char>(z < 40 ? 128 : 216)};
    return v;
}

inline HistogramSettings layered_settings() {
    HistogramSettings s;
    s.bins = 8;
    s.tf_entries = 16;
    s.interpolation = Interpolation::Nearest;
    return s;
}

// The interval of layer B: bins 3 and 4, entries 7 and 8.
inline Interval layer_b() { return {0.45, 0.55}; }

inline TfTable constant_table(int entries, double alpha) {
    TfTable t;
    t.entries = entries;
    t.alpha.assign(static_cast<std::size_t>(entries), alpha);
    return t;
}

}  // namespace vh::test

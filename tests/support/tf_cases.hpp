// TF tables shared by the tests of the adaptive marches: air transparent (the CT case the brick grid is for), and
// per-slice / per-view tables built from one.
#pragma once
#include <algorithm>
#include <cmath>

#include "core/tf_table.hpp"

namespace vh::test {

// Transparent below `cut` (air), a ramp and a bump above.
inline TfTable air_clear_tf(int entries, double cut, double scale = 1.0) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = x < cut ? 0.0
                              : std::clamp(scale * (0.03 * x + 0.3 * std::exp(-std::pow((x - 0.6) / 0.08, 2))), 0.0, 1.0);
    }
    return tf;
}

// `rows` slices of `base`, scaled per row, every third row clear.
inline TfTable per_slice_tf(const TfTable& base, int rows) {
    TfTable tf;
    tf.entries = base.entries;
    tf.rows = rows;
    tf.row_kind = TfRows::PerSlice;
    for (int r = 0; r < rows; ++r)
        for (int i = 0; i < base.entries; ++i)
            tf.alpha.push_back(r % 3 == 1 ? 0.0 : base.alpha[i] * (0.3 + 0.7 * r / rows));  // some rows all clear
    return tf;
}

// `rows` views' rows of `base`, more opaque per row.
inline TfTable per_view_tf(const TfTable& base, int rows) {
    TfTable tf;
    tf.entries = base.entries;
    tf.rows = rows;
    tf.row_kind = TfRows::PerView;
    for (int r = 0; r < rows; ++r)
        for (int i = 0; i < base.entries; ++i) tf.alpha.push_back(std::min(1.0, base.alpha[i] * (1 + 4 * r)));
    return tf;
}

}  // namespace vh::test

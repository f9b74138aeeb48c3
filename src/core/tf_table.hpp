// The sampled opacity table every layer passes around: N opacities per row, one or several rows (docs/semantics.md, Classification).
#pragma once
#include <cstddef>
#include <vector>

namespace vh {

// Which index selects the row of a 2D table (docs/semantics.md, Classification).
enum class TfRows { Single, PerSlice, PerView };

// N opacities per row, `rows` rows, row-major: alpha[row * entries + i].
struct TfTable {
    int entries = 0;
    int rows = 1;
    TfRows row_kind = TfRows::Single;
    std::vector<double> alpha;  // double so that 1 - alpha stays exact near alpha = 1

    double at(int row, int entry) const { return alpha[static_cast<std::size_t>(row) * entries + entry]; }
};

}  // namespace vh

// Work split across the ranks of a World: views of a histogram run, TFs of a search batch, in contiguous blocks.
#pragma once
#include <cstddef>
#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "core/histogram_types.hpp"
#include "core/tf_table.hpp"
#include "dist/world.hpp"
#include "render/histogram_engine.hpp"

namespace vh::dist {

// The block [first, last) of `count` items that rank `rank` of `ranks` takes: rank r starts at floor(r count / ranks),
// so the blocks are contiguous, in rank order, cover every item once and differ in size by at most one.
std::pair<std::size_t, std::size_t> block(std::size_t count, int ranks, int rank);

// Histograms as bytes (every field of ViewHistogram, doubles as their bit patterns) and back.
std::vector<std::byte> serialize(std::span<const ViewHistogram> histograms);
std::vector<ViewHistogram> deserialize(std::span<const std::byte> bytes);

// The rows of `tf` that views [first, last) use: a per-view table gives view i row min(i, rows - 1), so the block
// starting at `first` gets rows min(first + j, rows - 1); other tables are returned as they are.
TfTable rows_for_views(const TfTable& tf, std::size_t first, std::size_t last);

struct SplitTiming {
    double kernel_ms = 0.0;      // the slowest rank's kernel time
    std::uint64_t samples = 0;   // samples of all ranks
};

// engine.compute(tf, settings, views) with the views split across the ranks: every rank computes its block and
// every rank receives all histograms, in view order, bit for bit those of one process (each view's sums are
// integers, independent of the other views of a launch).
std::vector<ViewHistogram> compute_views(const World& world, HistogramEngine& engine, const TfTable& tf,
                                         const HistogramSettings& settings, const std::vector<View>& views,
                                         SplitTiming* timing = nullptr);

// result[t][v] = engine.compute_many_views(tfs, settings, views)[t][v] (compute_many for one view) with the TFs
// split across the ranks; the engine's evaluation count grows by tfs.size() * views.size() on every rank, as in one
// process.
std::vector<std::vector<ViewHistogram>> evaluate_batch(const World& world, HistogramEngine& engine,
                                                       const std::vector<TfTable>& tfs,
                                                       const HistogramSettings& settings,
                                                       const std::vector<View>& views);

}  // namespace vh::dist

// Glue of `optimize --method gradient` into run_search: request -> gradient search input, result -> report JSON.
#pragma once
#include <nlohmann/json.hpp>

#include "search/search.hpp"

namespace vh {

// The loss of a --metric: l1 -> smoothed L1, l2 -> squared L2, emd-hat -> EMD-hat (dual-potential subgradient);
// other metrics are rejected (UsageError).
GradientLossKind gradient_loss_for(const DistanceOptions& metric);
// Runs the gradient search for `views` with one goal each (the run caches of all views held together).
// `increase_asked` scales the first guess on the interval (GradientSearchInput::interval_factor).
GradientSearchResult run_gradient_method(HistogramEngine& engine, const SearchRequest& request,
                                         const std::vector<View>& views,
                                         const std::vector<std::vector<double>>& goals, double increase_asked);
nlohmann::json gradient_report(const GradientOptions& options, const GradientSearchResult& result);

}  // namespace vh

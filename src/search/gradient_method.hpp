// Glue of `optimize --method gradient` into run_search: request -> gradient search input, result -> report JSON.
#pragma once
#include <nlohmann/json.hpp>

#include "search/search.hpp"

namespace vh {

// The loss of a --metric: l1 -> smoothed L1, l2 -> squared L2; other metrics are rejected (UsageError).
GradientLossKind gradient_loss_for(const DistanceOptions& metric);
// Runs the gradient search for the request's view and goal, with the run cache of `engine`.
// `increase_asked` scales the first guess on the interval (GradientSearchInput::interval_factor).
GradientSearchResult run_gradient_method(HistogramEngine& engine, const SearchRequest& request,
                                         const std::vector<double>& goal, double increase_asked);
nlohmann::json gradient_report(const GradientOptions& options, const GradientSearchResult& result);

}  // namespace vh

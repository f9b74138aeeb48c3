// A session: one volume on one OpenCL device, keeping the device volume, counts and run caches between calls.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vishist/types.hpp"

namespace vishist {

class Session {
public:
    // `device`: a substring of "platform: name" (see devices()); default: the first GPU, else the first device.
    // Uploads the volume once. Throws Error when no OpenCL device is found or none matches.
    explicit Session(Volume volume, const std::optional<std::string>& device = std::nullopt);
    ~Session();
    Session(Session&&) noexcept;
    Session& operator=(Session&&) noexcept;
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    const Volume& volume() const;
    Device device() const;

    // Visibility histograms of `views` (all in one computation without `progress`, launched in chunks of about 2^25
    // samples; in blocks of views with it, so that returning false cancels between blocks; same numbers either way).
    HistogramResult histogram(const TransferFunction& tf, const std::vector<View>& views,
                              const HistogramSettings& settings = {}, const ProgressFn& progress = {});
    // Many TFs at one view (an editor's or a search's loop): through the run cache when settings.run_cache.
    std::vector<Histogram> histograms(const std::vector<TransferFunction>& tfs, const View& view,
                                      const HistogramSettings& settings = {});
    // One image W x H (`size`), or one pixel per ray (ray_spacing) without a size.
    Image render(const TransferFunction& tf, const View& view, std::optional<std::pair<int, int>> size = std::nullopt,
                 const RenderSettings& settings = {});
    // The TF search of docs/search.md; progress counts histogram evaluations.
    OptimizeResult optimize(const OptimizeRequest& request, const ProgressFn& progress = {});

    // Views whose run cache the session holds: the least recently used are dropped beyond run_cache_capacity()
    // views or 4 GiB (at most a quarter of the device's memory) of caches.
    std::size_t cached_views() const;
    static constexpr std::size_t run_cache_capacity() { return 360; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace vishist

// Views and TF batches split across ranks in contiguous blocks, their histograms gathered back in order.
#include "dist/view_split.hpp"

#include <algorithm>
#include <cstring>

namespace vh::dist {

std::pair<std::size_t, std::size_t> block(std::size_t count, int ranks, int rank) {
    if (ranks < 1 || rank < 0 || rank >= ranks)
        throw Error("block: rank " + std::to_string(rank) + " of " + std::to_string(ranks) + " ranks");
    const auto at = [&](int r) {
        return static_cast<std::size_t>((static_cast<unsigned __int128>(count) * static_cast<unsigned>(r)) /
                                        static_cast<unsigned>(ranks));
    };
    return {at(rank), at(rank + 1)};
}

namespace {

class Writer {
public:
    template <typename T>
    void put(const T& value) {
        const auto* p = reinterpret_cast<const std::byte*>(&value);
        bytes.insert(bytes.end(), p, p + sizeof(T));
    }
    template <typename T>
    void put_all(const std::vector<T>& values) {
        put<std::uint64_t>(values.size());
        for (const T& v : values) put(v);
    }
    std::vector<std::byte> bytes;
};

class Reader {
public:
    explicit Reader(std::span<const std::byte> bytes) : bytes_(bytes) {}
    template <typename T>
    T get() {
        if (at_ + sizeof(T) > bytes_.size()) throw Error("histograms received from another rank are truncated");
        T value;
        std::memcpy(&value, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
        return value;
    }
    template <typename T>
    std::vector<T> get_all() {
        const auto n = get<std::uint64_t>();
        if (n > (bytes_.size() - at_) / sizeof(T)) throw Error("histograms received from another rank are truncated");
        std::vector<T> out(n);
        for (T& v : out) v = get<T>();
        return out;
    }
    bool done() const { return at_ == bytes_.size(); }

private:
    std::span<const std::byte> bytes_;
    std::size_t at_ = 0;
};

void put_histograms(Writer& w, std::span<const ViewHistogram> histograms) {
    w.put<std::uint64_t>(histograms.size());
    for (const ViewHistogram& h : histograms) {
        w.put(h.view.yaw);
        w.put(h.view.pitch);
        w.put_all(h.visibility);
        w.put_all(h.visibility_sum);
        w.put_all(h.count);
        w.put(h.ray_opacity_sum);
        w.put(h.terminated_rays);
        w.put(h.ert_bound);
    }
}

std::vector<ViewHistogram> get_histograms(Reader& r) {
    const auto n = r.get<std::uint64_t>();
    std::vector<ViewHistogram> out;
    for (std::uint64_t i = 0; i < n; ++i) {
        ViewHistogram h;
        h.view.yaw = r.get<double>();
        h.view.pitch = r.get<double>();
        h.visibility = r.get_all<double>();
        h.visibility_sum = r.get_all<double>();
        h.count = r.get_all<std::uint64_t>();
        h.ray_opacity_sum = r.get<double>();
        h.terminated_rays = r.get<std::uint64_t>();
        h.ert_bound = r.get<double>();
        out.push_back(std::move(h));
    }
    return out;
}

}  // namespace

std::vector<std::byte> serialize(std::span<const ViewHistogram> histograms) {
    Writer w;
    put_histograms(w, histograms);
    return std::move(w.bytes);
}

std::vector<ViewHistogram> deserialize(std::span<const std::byte> bytes) {
    Reader r(bytes);
    std::vector<ViewHistogram> out = get_histograms(r);
    if (!r.done()) throw Error("histograms received from another rank have trailing bytes");
    return out;
}

TfTable rows_for_views(const TfTable& tf, std::size_t first, std::size_t last) {
    if (tf.row_kind != TfRows::PerView || tf.rows <= 1 || first >= last) return tf;
    TfTable out = tf;
    out.rows = static_cast<int>(last - first);
    out.alpha.clear();
    const auto entries = static_cast<std::size_t>(tf.entries);
    for (std::size_t v = first; v < last; ++v) {
        const std::size_t row = std::min(v, static_cast<std::size_t>(tf.rows - 1));
        out.alpha.insert(out.alpha.end(), tf.alpha.begin() + static_cast<std::ptrdiff_t>(row * entries),
                         tf.alpha.begin() + static_cast<std::ptrdiff_t>((row + 1) * entries));
    }
    return out;
}

std::vector<ViewHistogram> compute_views(const World& world, HistogramEngine& engine, const TfTable& tf,
                                         const HistogramSettings& settings, const std::vector<View>& views,
                                         SplitTiming* timing) {
    if (world.size() == 1) {
        std::vector<ViewHistogram> out = engine.compute(tf, settings, views);
        if (timing) *timing = {engine.last_timing().kernel_ms, engine.last_timing().samples};
        return out;
    }
    const auto [first, last] = block(views.size(), world.size(), world.rank());
    const std::vector<View> mine(views.begin() + static_cast<std::ptrdiff_t>(first),
                                 views.begin() + static_cast<std::ptrdiff_t>(last));
    std::vector<ViewHistogram> part;
    double kernel_ms = 0.0;
    std::uint64_t samples = 0;
    if (!mine.empty()) {
        part = engine.compute(rows_for_views(tf, first, last), settings, mine);
        kernel_ms = engine.last_timing().kernel_ms;
        samples = engine.last_timing().samples;
    }
    Writer w;
    w.put(kernel_ms);
    w.put(samples);
    put_histograms(w, part);
    std::vector<ViewHistogram> out;
    out.reserve(views.size());
    SplitTiming total;
    for (const std::vector<std::byte>& bytes : world.all_gather(w.bytes)) {
        Reader r(bytes);
        total.kernel_ms = std::max(total.kernel_ms, r.get<double>());
        total.samples += r.get<std::uint64_t>();
        for (ViewHistogram& h : get_histograms(r)) out.push_back(std::move(h));
    }
    if (out.size() != views.size())
        throw Error("ranks returned " + std::to_string(out.size()) + " histograms for " + std::to_string(views.size()) +
                    " views");
    if (timing) *timing = total;
    return out;
}

std::vector<std::vector<ViewHistogram>> evaluate_batch(const World& world, HistogramEngine& engine,
                                                       const std::vector<TfTable>& tfs,
                                                       const HistogramSettings& settings,
                                                       const std::vector<View>& views) {
    auto local = [&](const std::vector<TfTable>& part) {
        std::vector<std::vector<ViewHistogram>> out;
        if (part.empty()) return out;
        if (views.size() == 1) {
            for (ViewHistogram& h : engine.compute_many(part, settings, views.front())) out.push_back({std::move(h)});
            return out;
        }
        return engine.compute_many_views(part, settings, views);
    };
    if (world.size() == 1) return local(tfs);
    const auto [first, last] = block(tfs.size(), world.size(), world.rank());
    const std::vector<TfTable> mine(tfs.begin() + static_cast<std::ptrdiff_t>(first),
                                    tfs.begin() + static_cast<std::ptrdiff_t>(last));
    std::vector<ViewHistogram> flat;  // TF-major: [t][v]
    for (std::vector<ViewHistogram>& per_tf : local(mine))
        for (ViewHistogram& h : per_tf) flat.push_back(std::move(h));
    std::vector<std::vector<ViewHistogram>> out;
    out.reserve(tfs.size());
    for (const std::vector<std::byte>& bytes : world.all_gather(serialize(flat))) {
        std::vector<ViewHistogram> part = deserialize(bytes);
        if (part.size() % views.size() != 0) throw Error("a rank returned a partial TF batch");
        for (std::size_t t = 0; t < part.size(); t += views.size())
            out.emplace_back(std::make_move_iterator(part.begin() + static_cast<std::ptrdiff_t>(t)),
                             std::make_move_iterator(part.begin() + static_cast<std::ptrdiff_t>(t + views.size())));
    }
    if (out.size() != tfs.size())
        throw Error("ranks returned " + std::to_string(out.size()) + " histograms for " + std::to_string(tfs.size()) +
                    " TFs");
    engine.add_evaluations((tfs.size() - mine.size()) * views.size());
    return out;
}

}  // namespace vh::dist

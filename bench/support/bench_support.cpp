// Fixtures shared by the bench programs (bench_support.hpp).
#include "bench_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "io/volume_reader.hpp"

namespace vh::bench {

std::optional<std::string> device_filter() {
    const char* device = std::getenv("VISHIST_DEVICE");
    return device && *device ? std::optional<std::string>(device) : std::nullopt;
}

ClRuntime& runtime() {
    static ClRuntime instance(device_filter());
    return instance;
}

std::string engine_path() {
    const char* path = std::getenv("VISHIST_BENCH_VOLUME");
    return path && *path ? path : std::string(VISHIST_SHARED_DATA) + "/engine/engine.nhdr";
}

const Volume& engine_volume(VoxelType type) {
    static std::map<VoxelType, Volume> cache;
    auto it = cache.find(type);
    if (it != cache.end()) return it->second;
    Volume v = read_volume(engine_path());
    if (type == VoxelType::UInt16) {
        Volume wide = v;
        wide.type = VoxelType::UInt16;
        wide.data.resize(v.data.size() * 2);
        for (std::size_t i = 0; i < v.data.size(); ++i) {
            const std::uint16_t value = static_cast<std::uint16_t>(std::to_integer<std::uint8_t>(v.data[i]) * 257);
            std::memcpy(&wide.data[2 * i], &value, 2);
        }
        v = std::move(wide);
    }
    return cache.emplace(type, std::move(v)).first->second;
}

TfTable bench_tf(int entries) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        tf.alpha[i] = x < 0.1 ? 0.0 : std::min(1.0, 0.01 + 0.3 * std::exp(-std::pow((x - 0.7) / 0.1, 2)));
    }
    return tf;
}

std::vector<Dataset> datasets() {
    const std::string root = VISHIST_SHARED_DATA;
    std::vector<Dataset> out = {{"cthead", root + "/cthead/CThead.nhdr", 0.25},
                                {"lidc2_chest_ct", root + "/lidc2_chest_ct/LIDC2.nhdr", 0.35},
                                {"engine", root + "/engine/engine.nhdr", 0.2}};
    if (const char* ct = std::getenv("VISHIST_CT512")) out.push_back({"ct512", ct, 0.3});
    return out;
}

std::optional<Dataset> dataset_argument(benchmark::State& state) {
    std::vector<Dataset> all = datasets();
    if (state.range(0) >= 0 && state.range(0) < static_cast<long>(all.size()))
        return all[static_cast<std::size_t>(state.range(0))];
    state.SkipWithError("dataset not available (set VISHIST_CT512)");
    return std::nullopt;
}

const Volume& volume_of(const Dataset& d) {
    static std::map<std::string, Volume> cache;
    auto it = cache.find(d.path);
    if (it == cache.end()) it = cache.emplace(d.path, read_volume(d.path)).first;
    return it->second;
}

TfTable ct_tf(int entries, double air) {
    TfTable tf;
    tf.entries = entries;
    tf.alpha.resize(entries);
    for (int i = 0; i < entries; ++i) {
        const double x = (i + 0.5) / entries;
        const double soft = 0.05 * std::exp(-std::pow((x - (air + 0.08)) / 0.04, 2));
        const double bone = x > air + 0.2 ? std::min(0.6, (x - air - 0.2) * 3.0) : 0.0;
        tf.alpha[i] = x < air ? 0.0 : std::min(1.0, soft + bone);
    }
    return tf;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace vh::bench

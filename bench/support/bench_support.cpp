// Fixtures shared by the bench programs (bench_support.hpp).
#include "bench_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include "io/volume_reader.hpp"

namespace vh::bench {

ClRuntime& runtime() {
    static ClRuntime instance;
    return instance;
}

const Volume& engine_volume(VoxelType type) {
    static std::map<VoxelType, Volume> cache;
    auto it = cache.find(type);
    if (it != cache.end()) return it->second;
    Volume v = read_volume(std::string(VISHIST_SHARED_DATA) + "/engine/engine.nhdr");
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

}  // namespace vh::bench

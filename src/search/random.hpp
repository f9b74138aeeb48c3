// A seeded RNG with explicitly defined distributions, so a search gives the same result with every standard library.
#pragma once
#include <cstdint>
#include <random>

namespace vh {

// std::mt19937_64 is specified bit for bit by the standard; the std:: distributions are not, so these are written
// out: uniform reals from the top 53 bits, integers by rejection of the biased top range.
class SearchRng {
public:
    explicit SearchRng(std::uint64_t seed) : engine_(seed) {}

    std::uint64_t next() { return engine_(); }
    // Uniform in [0, 1).
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    // Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Uniform integer in [0, n), n >= 1.
    std::uint64_t below(std::uint64_t n) {
        const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;  // accept x < limit: limit is a multiple of n
        std::uint64_t x;
        do x = engine_();
        while (x >= limit);
        return x % n;
    }
    // Uniform integer in [lo, hi], lo <= hi.
    int between(int lo, int hi) { return lo + static_cast<int>(below(static_cast<std::uint64_t>(hi - lo) + 1)); }
    // True with probability p.
    bool chance(double p) { return uniform() < p; }

private:
    std::mt19937_64 engine_;
};

}  // namespace vh

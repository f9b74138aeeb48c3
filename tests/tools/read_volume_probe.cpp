// Reads one volume and prints its shape and range: the process whose peak memory docs/reliability.md reports
// (run under /usr/bin/time -v by scripts/reliability_report.sh). Exit 1 with the reader's one-line error on failure.
#include <cstdio>
#include <exception>

#include "io/volume_reader.hpp"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s VOLUME\n", argv[0]);
        return 2;
    }
    try {
        const vh::Volume v = vh::read_volume(argv[1]);
        const auto [lo, hi] = v.min_max();
        std::printf("%lld x %lld x %lld %s, %zu bytes, values %g..%g\n", static_cast<long long>(v.dims[0]),
                    static_cast<long long>(v.dims[1]), static_cast<long long>(v.dims[2]), vh::to_string(v.type).c_str(),
                    v.data.size(), lo, hi);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "read_volume_probe: error: %s\n", e.what());
        return 1;
    }
    return 0;
}

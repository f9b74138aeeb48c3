// libFuzzer harness for the reader named by VISHIST_FUZZ_TARGET (see fuzz_targets.hpp; build with -DVISHIST_FUZZ=ON,
// run with scripts/fuzz.sh): one source for every target.
#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const vh::fuzz::Target& target = vh::fuzz::target(VISHIST_FUZZ_TARGET);
    const vh::fuzz::Outcome outcome = vh::fuzz::run_target(target, data, size);
    const std::string broken = vh::fuzz::check_outcome(outcome, vh::fuzz::scratch_dir());
    if (!broken.empty()) {
        std::fprintf(stderr, "broken promise: %s\n", broken.c_str());
        std::abort();
    }
    return 0;
}

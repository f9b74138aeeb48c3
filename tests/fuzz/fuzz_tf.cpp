// libFuzzer harness for the tf reader (see fuzz_targets.hpp; build with -DVISHIST_FUZZ=ON, run with scripts/fuzz.sh).
#include <cstdlib>
#include <cstdio>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const vh::fuzz::Target& target = vh::fuzz::target("tf");
    const vh::fuzz::Outcome outcome = vh::fuzz::run_target(target, data, size);
    const std::string broken = vh::fuzz::check_outcome(outcome, vh::fuzz::scratch_dir());
    if (!broken.empty()) {
        std::fprintf(stderr, "broken promise: %s\n", broken.c_str());
        std::abort();
    }
    return 0;
}

// Replays every file of the fuzz corpus (tests/fuzz/corpus/<target>/) through the fuzz entry points in the normal
// build, so each CI run checks what the fuzzers found: no crash, no escaping exception, one-line errors naming the file.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_targets.hpp"

int main(int argc, char** argv) {
    namespace fs = std::filesystem;
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s CORPUS_DIR (holding one folder per target)\n", argv[0]);
        return 2;
    }
    int broken = 0;
    std::size_t total = 0;
    for (const vh::fuzz::Target& target : vh::fuzz::targets()) {
        const fs::path dir = fs::path(argv[1]) / target.name;
        std::vector<fs::path> files;
        if (fs::is_directory(dir))
            for (const auto& entry : fs::directory_iterator(dir))
                if (entry.is_regular_file()) files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        if (files.empty()) {
            std::printf("%-10s no corpus at %s\n", target.name, dir.c_str());
            ++broken;
            continue;
        }
        std::size_t accepted = 0, rejected = 0;
        for (const fs::path& file : files) {
            std::ifstream in(file, std::ios::binary);
            const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            try {
                const auto outcome = vh::fuzz::run_target(target, reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                                          bytes.size());
                const std::string problem = vh::fuzz::check_outcome(outcome, vh::fuzz::scratch_dir());
                if (!problem.empty()) {
                    std::printf("FAIL %s %s: %s\n", target.name, file.filename().c_str(), problem.c_str());
                    ++broken;
                }
                ++(outcome.accepted ? accepted : rejected);
            } catch (const std::exception& e) {
                std::printf("FAIL %s %s: unexpected exception: %s\n", target.name, file.filename().c_str(), e.what());
                ++broken;
            }
        }
        total += files.size();
        std::printf("%-10s %zu inputs replayed: %zu read, %zu rejected with a one-line error naming the file\n",
                    target.name, files.size(), accepted, rejected);
    }
    std::printf("%zu corpus inputs, %d broken promises\n", total, broken);
    fs::remove_all(vh::fuzz::scratch_dir());
    return broken == 0 ? 0 : 1;
}

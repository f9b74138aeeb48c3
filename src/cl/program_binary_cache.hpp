// An on-disk cache of built OpenCL program binaries, so a later run skips the compiler and the memory it takes.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vh {

using ProgramBinary = std::vector<unsigned char>;

// Everything a program binary depends on, as one text: the cache's format, the device and its driver, the build
// options and the program's whole source (includes inlined). Two keys are equal exactly when a binary built for one
// is valid for the other; the cache compares whole keys, so a hash collision between file names is only a miss.
std::string program_cache_key(const std::string& device_identity, const std::string& options, const std::string& source);

class ProgramBinaryCache {
public:
    // Entries live in `dir` (created on the first store); stores prune the oldest entries past `max_bytes`.
    ProgramBinaryCache(std::filesystem::path dir, std::uint64_t max_bytes);

    // The binary stored under `key`; nullopt when there is none, or the entry is truncated, corrupt or was written for
    // another key (a corrupt entry is removed, so the rebuild replaces it).
    std::optional<ProgramBinary> load(const std::string& key) const;

    // Stores `binary` under `key` (a temporary file and a rename, so a reader never sees half of it), then prunes.
    // Returns false, leaving the cache as it was, when the folder cannot be written: the cache only saves time.
    bool store(const std::string& key, const ProgramBinary& binary) const;

    // Removes `key`'s entry (a binary the driver refused).
    void remove(const std::string& key) const;

    // Where `key`'s entry is stored.
    std::filesystem::path entry_path(const std::string& key) const;
    const std::filesystem::path& dir() const { return dir_; }

private:
    void prune(const std::filesystem::path& keep) const;

    std::filesystem::path dir_;
    std::uint64_t max_bytes_;
};

}  // namespace vh

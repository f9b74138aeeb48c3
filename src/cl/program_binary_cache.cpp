// The program binary cache: one file per key, a header with sizes and a checksum, written atomically, pruned by age.
#include "cl/program_binary_cache.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include <unistd.h>

namespace vh {

namespace {

// An entry: the magic, three little-endian u64 (key bytes, binary bytes, FNV-1a of key and binary), the key, the binary.
constexpr std::array<char, 8> magic = {'V', 'H', 'P', 'B', 'I', 'N', '0', '1'};
constexpr std::size_t header_bytes = magic.size() + 3 * sizeof(std::uint64_t);
// Bumped when the entry layout or what a key covers changes, so older entries become misses.
constexpr const char* key_format = "vishist program binary cache, key format 1";

std::uint64_t fnv1a(const unsigned char* data, std::size_t size, std::uint64_t hash = 1469598103934665603ull) {
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ data[i]) * 1099511628211ull;
    return hash;
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t hash = 1469598103934665603ull) {
    return fnv1a(reinterpret_cast<const unsigned char*>(text.data()), text.size(), hash);
}

std::uint64_t checksum(const std::string& key, const unsigned char* binary, std::size_t size) {
    return fnv1a(binary, size, fnv1a(key));
}

void put_u64(std::string& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint64_t get_u64(const char* p) {
    std::uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(p[i]);
    return v;
}

bool is_entry(const std::filesystem::directory_entry& e) {
    return e.is_regular_file() && e.path().extension() == ".bin";
}

}  // namespace

std::string program_cache_key(const std::string& device_identity, const std::string& options, const std::string& source) {
    return std::string(key_format) + "\ndevice: " + device_identity + "\noptions: " + options + "\nsource (" +
           std::to_string(source.size()) + " bytes):\n" + source;
}

ProgramBinaryCache::ProgramBinaryCache(std::filesystem::path dir, std::uint64_t max_bytes)
    : dir_(std::move(dir)), max_bytes_(max_bytes) {}

std::filesystem::path ProgramBinaryCache::entry_path(const std::string& key) const {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.bin", static_cast<unsigned long long>(fnv1a(key)));
    return dir_ / name;
}

std::optional<ProgramBinary> ProgramBinaryCache::load(const std::string& key) const {
    const std::filesystem::path path = entry_path(key);
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;  // a miss
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const bool header_ok = bytes.size() >= header_bytes && std::equal(magic.begin(), magic.end(), bytes.begin());
    const std::uint64_t key_size = header_ok ? get_u64(bytes.data() + 8) : 0;
    const std::uint64_t binary_size = header_ok ? get_u64(bytes.data() + 16) : 0;
    const bool sizes_ok = header_ok && key_size <= bytes.size() && binary_size <= bytes.size() &&
                          header_bytes + key_size + binary_size == bytes.size();
    if (!sizes_ok) {  // truncated or not an entry: rebuilt and replaced
        remove(key);
        return std::nullopt;
    }
    const char* key_at = bytes.data() + header_bytes;
    const auto* binary_at = reinterpret_cast<const unsigned char*>(key_at + key_size);
    if (key_size != key.size() || std::memcmp(key_at, key.data(), key.size()) != 0)
        return std::nullopt;  // another key whose file name collides: a miss; the store overwrites it
    if (checksum(key, binary_at, binary_size) != get_u64(bytes.data() + 24)) {
        remove(key);
        return std::nullopt;
    }
    std::error_code ignored;  // the age only orders pruning; a read-only cache still serves its entries
    std::filesystem::last_write_time(path, std::filesystem::file_time_type::clock::now(), ignored);
    return ProgramBinary(binary_at, binary_at + binary_size);
}

bool ProgramBinaryCache::store(const std::string& key, const ProgramBinary& binary) const {
    std::error_code error;
    std::filesystem::create_directories(dir_, error);
    if (error) return false;
    std::string header(magic.begin(), magic.end());
    put_u64(header, key.size());
    put_u64(header, binary.size());
    put_u64(header, checksum(key, binary.data(), binary.size()));
    const std::filesystem::path path = entry_path(key);
    const std::filesystem::path temp = path.string() + "." + std::to_string(::getpid()) + ".tmp";
    {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        out.write(header.data(), static_cast<std::streamsize>(header.size()));
        out.write(key.data(), static_cast<std::streamsize>(key.size()));
        out.write(reinterpret_cast<const char*>(binary.data()), static_cast<std::streamsize>(binary.size()));
        out.close();
        if (!out) {
            std::filesystem::remove(temp, error);
            return false;
        }
    }
    std::filesystem::rename(temp, path, error);
    if (error) {
        std::filesystem::remove(temp, error);
        return false;
    }
    prune(path);
    return true;
}

void ProgramBinaryCache::remove(const std::string& key) const {
    std::error_code ignored;  // already gone, or a read-only cache: the next store replaces it either way
    std::filesystem::remove(entry_path(key), ignored);
}

void ProgramBinaryCache::prune(const std::filesystem::path& keep) const {
    struct Entry {
        std::filesystem::path path;
        std::filesystem::file_time_type time;
        std::uint64_t bytes;
    };
    std::vector<Entry> entries;
    std::uint64_t total = 0;
    std::error_code error;
    for (std::filesystem::directory_iterator it(dir_, error), end; !error && it != end; it.increment(error)) {
        if (it->path().extension() == ".tmp") {  // left by a process killed between its write and its rename
            std::error_code e;
            const auto written = it->last_write_time(e);
            if (!e && written < std::filesystem::file_time_type::clock::now() - std::chrono::hours(1))
                std::filesystem::remove(it->path(), e);
            continue;
        }
        if (!is_entry(*it) || it->path() == keep) continue;
        std::error_code e1, e2;
        Entry entry{it->path(), it->last_write_time(e1), it->file_size(e2)};
        if (e1 || e2) continue;
        total += entry.bytes;
        entries.push_back(std::move(entry));
    }
    std::error_code kept_error;
    if (const std::uintmax_t kept = std::filesystem::file_size(keep, kept_error); !kept_error) total += kept;
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.time < b.time; });
    // Oldest first; the entry just stored stays even when it alone is over the bound.
    for (std::size_t i = 0; i < entries.size() && total > max_bytes_; ++i) {
        std::filesystem::remove(entries[i].path, error);
        if (!error) total -= entries[i].bytes;
    }
}

}  // namespace vh

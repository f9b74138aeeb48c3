// The program binary cache's file handling: round trip, truncated and corrupt entries, key changes, collisions, bound.
#include <gtest/gtest.h>

#include <fstream>

#include "cl/program_binary_cache.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

ProgramBinary bytes(std::size_t n, unsigned char seed) {
    ProgramBinary b(n);
    for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<unsigned char>(seed + 31 * i);
    return b;
}

std::size_t entries(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.path().extension() == ".bin";
    return n;
}

TEST(ProgramCacheKey, ChangesWithTheDeviceTheOptionsAndTheSource) {
    const std::string key = program_cache_key("pocl 3.1: cpu", "-DA=1", "kernel void k() {}");
    EXPECT_EQ(key, program_cache_key("pocl 3.1: cpu", "-DA=1", "kernel void k() {}"));
    EXPECT_NE(key, program_cache_key("pocl 3.2: cpu", "-DA=1", "kernel void k() {}"));
    EXPECT_NE(key, program_cache_key("pocl 3.1: cpu", "-DA=2", "kernel void k() {}"));
    EXPECT_NE(key, program_cache_key("pocl 3.1: cpu", "-DA=1", "kernel void k() { }"));
    // The fields cannot run into each other: moving text from the options into the source is another key.
    EXPECT_NE(program_cache_key("d", "-DA", "=1\nx"), program_cache_key("d", "-DA=1", "x"));
}

TEST(ProgramBinaryCache, StoresAndLoadsTheSameBytes) {
    const auto dir = test::temp_dir("pbc-roundtrip") / "nested" / "vishist";  // created by the first store
    const ProgramBinaryCache cache(dir, 1 << 20);
    const std::string key = program_cache_key("dev", "-DX", "source");
    EXPECT_FALSE(cache.load(key).has_value());
    const ProgramBinary binary = bytes(5000, 7);
    ASSERT_TRUE(cache.store(key, binary));
    EXPECT_TRUE(std::filesystem::exists(cache.entry_path(key)));
    const auto loaded = cache.load(key);
    ASSERT_TRUE(loaded.has_value());
    EXPECT_EQ(*loaded, binary);
    EXPECT_EQ(entries(dir), 1u);  // no temporary file left beside it
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
}

TEST(ProgramBinaryCache, ATruncatedEntryIsAMissAndIsRemoved) {
    const auto dir = test::temp_dir("pbc-truncated");
    const ProgramBinaryCache cache(dir, 1 << 20);
    const std::string key = program_cache_key("dev", "-DX", "source");
    ASSERT_TRUE(cache.store(key, bytes(4000, 1)));
    for (const std::uintmax_t keep : {std::uintmax_t{3999 + 40}, std::uintmax_t{20}, std::uintmax_t{0}}) {
        ASSERT_TRUE(cache.store(key, bytes(4000, 1)));
        std::filesystem::resize_file(cache.entry_path(key), keep);
        EXPECT_FALSE(cache.load(key).has_value()) << "kept " << keep << " bytes";
        EXPECT_FALSE(std::filesystem::exists(cache.entry_path(key))) << "kept " << keep << " bytes";
    }
}

TEST(ProgramBinaryCache, AFlippedByteIsAMiss) {
    const auto dir = test::temp_dir("pbc-corrupt");
    const ProgramBinaryCache cache(dir, 1 << 20);
    const std::string key = program_cache_key("dev", "-DX", "source");
    ASSERT_TRUE(cache.store(key, bytes(4000, 1)));
    std::string file = test::read_file(cache.entry_path(key));
    file[file.size() - 100] = static_cast<char>(file[file.size() - 100] ^ 0x10);  // inside the binary
    test::write_file(cache.entry_path(key), file);
    EXPECT_FALSE(cache.load(key).has_value());
    // A file that is not an entry at all.
    test::write_file(cache.entry_path(key), "not a program binary");
    EXPECT_FALSE(cache.load(key).has_value());
}

TEST(ProgramBinaryCache, AnotherKeyMissesEvenInTheSameFile) {
    const auto dir = test::temp_dir("pbc-keys");
    const ProgramBinaryCache cache(dir, 1 << 20);
    const std::string a = program_cache_key("dev", "-DX=1", "source"), b = program_cache_key("dev", "-DX=2", "source");
    ASSERT_TRUE(cache.store(a, bytes(100, 1)));
    EXPECT_FALSE(cache.load(b).has_value());
    // b's file holding a's entry (as a file-name collision would): still a miss, and a's entry is intact.
    std::filesystem::copy_file(cache.entry_path(a), cache.entry_path(b));
    EXPECT_FALSE(cache.load(b).has_value());
    ASSERT_TRUE(cache.load(a).has_value());
    ASSERT_TRUE(cache.store(b, bytes(100, 2)));
    EXPECT_EQ(*cache.load(b), bytes(100, 2));
    EXPECT_EQ(*cache.load(a), bytes(100, 1));
}

TEST(ProgramBinaryCache, StoresPruneTheOldestEntriesPastTheBound) {
    const auto dir = test::temp_dir("pbc-bound");
    const ProgramBinaryCache cache(dir, 25000);  // room for two entries of 10 000 bytes
    std::vector<std::string> keys;
    for (int i = 0; i < 4; ++i) {
        keys.push_back(program_cache_key("dev", "-DI=" + std::to_string(i), "source"));
        ASSERT_TRUE(cache.store(keys.back(), bytes(10000, static_cast<unsigned char>(i))));
        // Distinct ages in the past (file times have a coarse resolution on some file systems).
        std::filesystem::last_write_time(cache.entry_path(keys.back()), std::filesystem::file_time_type::clock::now() -
                                                                             std::chrono::seconds(100 - 10 * i));
    }
    EXPECT_EQ(entries(dir), 2u);
    EXPECT_FALSE(cache.load(keys[0]).has_value());
    EXPECT_FALSE(cache.load(keys[1]).has_value());
    EXPECT_TRUE(cache.load(keys[2]).has_value());
    EXPECT_TRUE(cache.load(keys[3]).has_value());
    // Entries dated in the future (a clock set back): the entry just stored still stays, the oldest other goes.
    for (const int i : {2, 3})
        std::filesystem::last_write_time(cache.entry_path(keys[i]), std::filesystem::file_time_type::clock::now() +
                                                                        std::chrono::hours(1) + std::chrono::seconds(i));
    ASSERT_TRUE(cache.store(keys[0], bytes(10000, 0)));
    EXPECT_EQ(entries(dir), 2u);
    EXPECT_TRUE(cache.load(keys[0]).has_value());
    EXPECT_FALSE(cache.load(keys[2]).has_value());
    EXPECT_TRUE(cache.load(keys[3]).has_value());
    // A temporary file an hour old (a writer killed before its rename) goes at the next store; a recent one stays.
    test::write_file(dir / "0000000000000000.bin.1.tmp", "half");
    test::write_file(dir / "0000000000000000.bin.2.tmp", "half");
    std::filesystem::last_write_time(dir / "0000000000000000.bin.1.tmp",
                                     std::filesystem::file_time_type::clock::now() - std::chrono::hours(2));
    ASSERT_TRUE(cache.store(keys[1], bytes(100, 1)));
    EXPECT_FALSE(std::filesystem::exists(dir / "0000000000000000.bin.1.tmp"));
    EXPECT_TRUE(std::filesystem::exists(dir / "0000000000000000.bin.2.tmp"));
    // One entry larger than the bound is still kept (the one just stored).
    const ProgramBinaryCache tiny(test::temp_dir("pbc-tiny"), 10);
    ASSERT_TRUE(tiny.store(keys[0], bytes(1000, 3)));
    EXPECT_TRUE(tiny.load(keys[0]).has_value());
}

TEST(ProgramBinaryCache, AFolderThatCannotBeWrittenOnlyFailsTheStore) {
    const auto dir = test::temp_dir("pbc-unwritable");
    test::write_file(dir / "file", "x");
    const ProgramBinaryCache cache(dir / "file" / "cache", 1 << 20);  // under a regular file: never a folder
    const std::string key = program_cache_key("dev", "", "source");
    EXPECT_FALSE(cache.store(key, bytes(10, 1)));
    EXPECT_FALSE(cache.load(key).has_value());
}

}  // namespace
}  // namespace vh

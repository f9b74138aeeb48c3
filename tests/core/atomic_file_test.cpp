// Tests of core/atomic_file: a whole text lands or nothing does, through symlinks and into FIFOs.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, ReplacesARegularFileWholeAndLeavesNoTemporaryBeside) {
    const fs::path dir = test::temp_dir("atomic_file");
    const fs::path target = dir / "out.json";
    test::write_file(target, "old contents that are longer than the new ones");
    write_text_atomically(target.string(), "{\"new\": 1}\n");
    EXPECT_EQ(test::read_file(target), "{\"new\": 1}\n");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, FollowsASymlinkAndKeepsTheLink) {
    const fs::path dir = test::temp_dir("atomic_file_link");
    const fs::path real = dir / "real.txt", link = dir / "link.txt";
    test::write_file(real, "before");
    fs::create_symlink(real, link);
    write_text_atomically(link.string(), "after");
    EXPECT_TRUE(fs::is_symlink(link));
    EXPECT_EQ(test::read_file(real), "after");
}

TEST(AtomicFile, WritesIntoAFifoInPlace) {
    const fs::path dir = test::temp_dir("atomic_file_fifo");
    const fs::path fifo = dir / "pipe";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    std::future<std::string> reader = std::async(std::launch::async, [&] {
        std::ifstream in(fifo);
        std::stringstream all;
        all << in.rdbuf();
        return all.str();
    });
    write_text_atomically(fifo.string(), "through the pipe\n");
    EXPECT_EQ(reader.get(), "through the pipe\n");
    EXPECT_FALSE(fs::is_regular_file(fifo));  // still a FIFO, not replaced by a file
}

TEST(AtomicFile, AMissingFolderIsAnInputErrorNamingThePath) {
    const fs::path target = test::temp_dir("atomic_file_missing") / "no" / "such" / "dir" / "out.txt";
    try {
        write_text_atomically(target.string(), "x");
        FAIL() << "no throw";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(target));
}

}  // namespace
}  // namespace vh

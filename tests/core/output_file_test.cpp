// Outputs go where the user points: regular files atomically, symlinks followed (the link stays), FIFOs, character
// devices and "-" written in place; a full file system (RLIMIT_FSIZE) or an unwritable folder leaves the old file.
// Never aimed at real device nodes: a private FIFO, a private device node (mknod of the null device) and symlinks.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <iterator>
#include <thread>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/interrupt.hpp"
#include "core/output_file.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

namespace fs = std::filesystem;


std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(OutputFile, RegularFileIsReplacedAtomicallyKeepingItsMode) {
    const auto dir = test::temp_dir("out-regular");
    const auto path = dir / "a.json";
    write_output_file(path.string(), "first");
    EXPECT_EQ(test::read_file(path), "first");
    ::chmod(path.c_str(), 0640);
    write_output_file(path.string(), "second");
    EXPECT_EQ(test::read_file(path), "second");
    struct stat st {};
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0640u);
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"a.json"});  // no temporary file left
}

TEST(OutputFile, SymlinkIsFollowedAndKept) {
    const auto dir = test::temp_dir("out-link");
    fs::create_directories(dir / "real");
    fs::create_directories(dir / "links");
    test::write_file(dir / "real/target.json", "old");
    fs::create_symlink("../real/target.json", dir / "links/out.json");  // relative, resolved from the link's folder
    fs::create_symlink("out.json", dir / "links/chain.json");           // a link to a link
    write_output_file((dir / "links/chain.json").string(), "new");
    EXPECT_TRUE(fs::is_symlink(dir / "links/out.json"));
    EXPECT_TRUE(fs::is_symlink(dir / "links/chain.json"));
    EXPECT_EQ(test::read_file(dir / "real/target.json"), "new");
    EXPECT_EQ(names_in(dir / "real"), std::vector<std::string>{"target.json"});
    EXPECT_EQ(names_in(dir / "links"), (std::vector<std::string>{"chain.json", "out.json"}));
    // A dangling link: its target is created, the link stays.
    fs::create_symlink("../real/fresh.json", dir / "links/dangling.json");
    write_output_file((dir / "links/dangling.json").string(), "fresh");
    EXPECT_TRUE(fs::is_symlink(dir / "links/dangling.json"));
    EXPECT_EQ(test::read_file(dir / "real/fresh.json"), "fresh");
    // A loop is an error, not a hang.
    fs::create_symlink("loop2", dir / "links/loop1");
    fs::create_symlink("loop1", dir / "links/loop2");
    try {
        write_output_file((dir / "links/loop1").string(), "x");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("too many levels of symbolic links"), std::string::npos) << e.what();
    }
}

TEST(OutputFile, FifoIsWrittenInPlace) {
    const auto dir = test::temp_dir("out-fifo");
    const auto fifo = dir / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] { received = test::read_file(fifo); });
    write_output_file(fifo.string(), std::string(200000, 'x'));  // more than a pipe buffer
    reader.join();
    EXPECT_EQ(received.size(), 200000u);
    struct stat st {};
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));  // not replaced by a regular file
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"pipe"});
}

TEST(OutputFile, CharacterDeviceBehindASymlinkIsWrittenInPlace) {
    const auto dir = test::temp_dir("out-chardev");
    const auto node = dir / "null-device";  // a private node of the null device (1, 3), never a real /dev entry
    ASSERT_EQ(::mknod(node.c_str(), S_IFCHR | 0600, makedev(1, 3)), 0) << "mknod needs CAP_MKNOD";
    fs::create_symlink(node, dir / "link");
    EXPECT_EQ(resolve_output((dir / "link").string()).kind, OutputKind::Stream);
    write_output_file((dir / "link").string(), "discarded");
    struct stat st {};
    ASSERT_EQ(::lstat(node.c_str(), &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
    EXPECT_TRUE(fs::is_symlink(dir / "link"));
    EXPECT_EQ(names_in(dir), (std::vector<std::string>{"link", "null-device"}));
}

TEST(OutputFile, DashIsStandardOutput) {
    const auto dir = test::temp_dir("out-dash");
    const auto captured = dir / "stdout.txt";
    std::fflush(stdout);
    const int saved = ::dup(1);
    const int fd = ::open(captured.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ASSERT_GE(fd, 0);
    ::dup2(fd, 1);
    ::close(fd);
    write_output_file("-", "to stdout\n");
    ::dup2(saved, 1);
    ::close(saved);
    EXPECT_EQ(test::read_file(captured), "to stdout\n");
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"stdout.txt"});
}

TEST(OutputFile, DirectoryIsAnError) {
    const auto dir = test::temp_dir("out-dir");
    EXPECT_THROW(write_output_file(dir.string(), "x"), InputError);
}

// Runs `body` in a child process (it may change limits or drop privileges) and returns its exit status.
int in_child(const std::function<int()>& body) {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(body());
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// check_output_path: what write_output_file would refuse, refused before any work, without writing or opening.
TEST(OutputFile, CheckOutputPathRefusesWhatAWriteWouldAndWritesNothing) {
    const auto dir = test::temp_dir("out-check");
    EXPECT_NO_THROW(check_output_path((dir / "new.json").string()));
    EXPECT_NO_THROW(check_output_path("-"));
    const auto fifo = dir / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_NO_THROW(check_output_path(fifo.string()));  // no reader: opening it would block
    fs::create_symlink(dir / "store/h.json", dir / "dangling.json");
    try {
        check_output_path((dir / "dangling.json").string());  // its target's folder does not exist
        ADD_FAILURE() << "no error for a symlink into a missing folder";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot create a file in " + (dir / "store").string()), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(check_output_path((dir / "missing/x.json").string()), InputError);
    EXPECT_THROW(check_output_path(dir.string()), InputError);  // a folder
    test::write_file(dir / "plain", "x");
    EXPECT_THROW(check_output_path((dir / "plain/x.json").string()), InputError);  // a file is no folder
    EXPECT_EQ(names_in(dir), (std::vector<std::string>{"dangling.json", "pipe", "plain"}));
}

TEST(OutputFile, FullFileSystemLeavesTheOldFile) {
    const auto dir = test::temp_dir("out-full");
    const auto path = dir / "h.json";
    test::write_file(path, "old contents");
    const int status = in_child([&] {
        install_interrupt_handlers();  // SIGXFSZ ignored: write() fails with EFBIG, as in main
        rlimit limit{4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        try {
            write_output_file(path.string(), std::string(100000, 'y'));
        } catch (const InputError& e) {
            const std::string what = e.what();
            return what.find("File too large") != std::string::npos && what.find("not changed") != std::string::npos ? 0 : 2;
        }
        return 1;
    });
    EXPECT_EQ(status, 0) << "1: no error, 2: unclear error";
    EXPECT_EQ(test::read_file(path), "old contents");
    EXPECT_EQ(names_in(dir), std::vector<std::string>{"h.json"});
}

TEST(OutputFile, UnwritableFolderIsAClearError) {
    const auto dir = test::temp_dir("out-ro");
    fs::create_directories(dir / "ro");
    ::chmod((dir / "ro").c_str(), 0555);
    ::chmod(dir.c_str(), 0755);
    const int status = in_child([&] {
        if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) return 3;  // root ignores modes
        try {
            write_output_file((dir / "ro/out.json").string(), "x");
        } catch (const InputError& e) {
            return std::string(e.what()).find("cannot create a file in") != std::string::npos ? 0 : 2;
        }
        return 1;
    });
    EXPECT_EQ(status, 0) << "1: no error, 2: unclear error, 3: cannot drop privileges";
    EXPECT_FALSE(fs::exists(dir / "ro/out.json"));
    EXPECT_TRUE(fs::is_empty(dir / "ro"));
}

}  // namespace
}  // namespace vh

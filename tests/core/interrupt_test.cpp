// Ctrl-C handling (core/interrupt.hpp) in a child process: one message, exit status 130 and the pending temporary
// file removed, also when a library installs its own handler later (LLVM does, with SA_RESETHAND, at the first
// kernel build) and when two signals arrive while the first is being handled.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "core/interrupt.hpp"
#include "support/test_support.hpp"

namespace vh {
namespace {

namespace fs = std::filesystem;

int count_of(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

void wait_for_file(const fs::path& path) {
    for (int i = 0; i < 1000 && !fs::exists(path); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

// A foreign handler as LLVM's: installed with SA_RESETHAND (the next signal meets the default action) and slow to
// hand the signal on (here it never does).
extern "C" void foreign_handler(int) { ::sleep(2); }

TEST(Interrupt, AHandlerALibraryInstallsLaterDoesNotTakeTheSignal) {
    const auto dir = test::temp_dir("interrupt-foreign");
    const fs::path err = dir / "stderr.txt", temp = dir / ".out.json.tmp1", ready = dir / "ready";
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        ::dup2(fd, 2);
        install_interrupt_handlers();
        ::close(::open(temp.c_str(), O_WRONLY | O_CREAT, 0600));
        set_pending_temp_file(temp.c_str());
        struct sigaction foreign {};
        foreign.sa_handler = foreign_handler;
        foreign.sa_flags = SA_RESETHAND | SA_NODEFER;
        sigemptyset(&foreign.sa_mask);
        ::sigaction(SIGINT, &foreign, nullptr);
        ::close(::open(ready.c_str(), O_WRONLY | O_CREAT, 0600));
        for (int i = 0; i < 100; ++i) ::usleep(100000);
        ::_exit(0);
    }
    ASSERT_GT(pid, 0);
    wait_for_file(ready);
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, SIGINT);  // may find the process gone already
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_EQ(count_of(test::read_file(err), "vishist: error: interrupted (SIGINT)"), 1) << test::read_file(err);
    EXPECT_FALSE(fs::exists(temp));
}

TEST(Interrupt, TwoSignalsWhileTheFirstIsHandledGiveOneMessage) {
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const auto dir = test::temp_dir("interrupt-twice");
    const fs::path ready = dir / "ready";
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(pipe_fds[0]);
        ::dup2(pipe_fds[1], 2);
        install_interrupt_handlers();
        // Fill the pipe, so the handling of the first signal blocks in its write until the parent reads.
        ::fcntl(2, F_SETFL, ::fcntl(2, F_GETFL) | O_NONBLOCK);
        const std::string filler(4096, 'x');
        while (::write(2, filler.data(), filler.size()) > 0) {
        }
        ::fcntl(2, F_SETFL, ::fcntl(2, F_GETFL) & ~O_NONBLOCK);
        // A second thread (as PoCL's), free to take the second signal if it is not blocked there.
        std::thread([] { for (int i = 0; i < 100; ++i) ::usleep(100000); }).detach();
        ::close(::open(ready.c_str(), O_WRONLY | O_CREAT, 0600));
        for (int i = 0; i < 100; ++i) ::usleep(100000);
        ::_exit(0);
    }
    ASSERT_GT(pid, 0);
    ::close(pipe_fds[1]);
    wait_for_file(ready);
    ASSERT_EQ(::kill(pid, SIGINT), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::kill(pid, SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::string received;
    char buffer[65536];
    for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) received.append(buffer, static_cast<std::size_t>(n));
    ::close(pipe_fds[0]);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_EQ(count_of(received, "vishist: error: interrupted (SIGINT)"), 1) << received.substr(std::min(received.size(), received.find_first_not_of('x')));
}

}  // namespace
}  // namespace vh

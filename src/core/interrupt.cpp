// Interrupts (SIGINT/SIGTERM): remove the pending temporary file, print one line, _exit with 128 + signal.
#include "core/interrupt.hpp"

#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <thread>

namespace vh {

namespace {

// Process-wide by nature: a signal handler can reach nothing else. Written only by set_pending_temp_file().
char g_pending[4096];
std::atomic<bool> g_has_pending{false};
std::atomic<bool> g_progress_line_open{false};

void write_all(const char* text) {
    std::size_t left = std::strlen(text);
    while (left > 0) {
        const ssize_t n = ::write(2, text, left);
        if (n <= 0) return;
        text += n;
        left -= static_cast<std::size_t>(n);
    }
}

extern "C" void on_interrupt(int sig) {
    if (g_has_pending.load()) ::unlink(g_pending);
    if (g_progress_line_open.load()) write_all("\n");
    write_all(sig == SIGINT ? "vishist: error: interrupted (SIGINT); unfinished outputs were not written\n"
                            : "vishist: error: terminated (SIGTERM); unfinished outputs were not written\n");
    ::_exit(128 + sig);
}

}  // namespace

void install_interrupt_handlers() {
    // The signals are taken by one thread in sigwait(), blocked in every other thread (the threads started later,
    // PoCL's, inherit the mask). A handler alone is not enough: the OpenCL compiler (LLVM) installs its own
    // handlers with SA_RESETHAND over ours when it first builds a kernel, so a second Ctrl-C arriving while the
    // first is handled met the default action: death by signal, no message, the temporary file left behind; and
    // two signals handled in two threads at once printed the message twice.
    sigset_t interrupts;
    sigemptyset(&interrupts);
    sigaddset(&interrupts, SIGINT);
    sigaddset(&interrupts, SIGTERM);
    // The handler stays for threads that already run unblocked (an MPI library's, started before this call).
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    action.sa_mask = interrupts;
    ::sigaction(SIGINT, &action, nullptr);
    ::sigaction(SIGTERM, &action, nullptr);
    std::signal(SIGXFSZ, SIG_IGN);
    ::pthread_sigmask(SIG_BLOCK, &interrupts, nullptr);
    // Process-wide by nature, like the signals it takes; it ends with the process.
    std::thread([interrupts] {
        int sig = 0;
        while (::sigwait(&interrupts, &sig) != 0) {
        }
        on_interrupt(sig);
    }).detach();
}

void set_pending_temp_file(const char* path) {
    if (path == nullptr || std::strlen(path) >= sizeof g_pending) {
        g_has_pending.store(false);
        return;
    }
    g_has_pending.store(false);
    std::memcpy(g_pending, path, std::strlen(path) + 1);
    g_has_pending.store(true);
}

void set_open_progress_line(bool open) { g_progress_line_open.store(open); }

}  // namespace vh

// The program-building child: spawned with posix_spawn (safe after OpenCL started threads), source in a memfd.
#include "cl/program_build_child.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <iterator>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cl/cl_runtime.hpp"

extern char** environ;

namespace vh {

namespace {

// A file descriptor closed when it goes out of scope.
class Fd {
public:
    explicit Fd(int fd = -1) : fd_(fd) {}
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd() { close(); }
    int get() const { return fd_; }
    void close() {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

private:
    int fd_;
};

bool write_all(int fd, const char* data, std::size_t size) {
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        data += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

// The source as a sealed-off in-memory file the child reads as its standard input: no pipe, so a child that dies
// early cannot raise SIGPIPE here.
int source_file(const std::string& source) {
    const int fd = ::memfd_create("vishist-program-source", MFD_CLOEXEC);
    if (fd < 0) return -1;
    if (!write_all(fd, source.data(), source.size()) || ::lseek(fd, 0, SEEK_SET) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

}  // namespace

std::optional<ProgramBinary> build_program_in_child(const std::string& executable, const std::string& device,
                                                    const std::string& options, const std::string& specializations,
                                                    const std::string& source) {
    Fd input(source_file(source));
    if (input.get() < 0) return std::nullopt;
    int out_pipe[2];
    if (::pipe2(out_pipe, O_CLOEXEC) != 0) return std::nullopt;
    Fd out_read(out_pipe[0]), out_write(out_pipe[1]);

    posix_spawn_file_actions_t actions;
    if (posix_spawn_file_actions_init(&actions) != 0) return std::nullopt;
    posix_spawn_file_actions_adddup2(&actions, input.get(), STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, out_write.get(), STDOUT_FILENO);
    // The child's messages would repeat the in-process build's: a failed child is retried here, which reports.
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    std::string flag = program_build_child_flag, device_arg = device, options_arg = options, name = "vishist";
    std::string specializations_arg = specializations, parent = std::to_string(::getpid());
    std::vector<char*> argv = {name.data(),        flag.data(),   device_arg.data(), options_arg.data(),
                               specializations_arg.data(), parent.data(), nullptr};
    pid_t child = -1;
    const int spawned = posix_spawn(&child, executable.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    out_write.close();
    input.close();
    if (spawned != 0) return std::nullopt;

    ProgramBinary binary;
    char buffer[1 << 16];
    for (;;) {
        const ssize_t n = ::read(out_read.get(), buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        binary.insert(binary.end(), buffer, buffer + n);
    }
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || binary.empty()) return std::nullopt;
    return binary;
}

int run_program_build_child(int argc, char** argv) {
    if (argc != 6) {
        std::fprintf(stderr, "vishist: %s takes a device, build options, work-group specializations and a pid\n",
                     program_build_child_flag);
        return 2;
    }
    // Dies with the command (Ctrl-C or a kill of the parent alone): nothing waits for it any more. A command that
    // died before this line is no longer the parent.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (std::to_string(::getppid()) != argv[5]) return 1;
    // PoCL reads it when it writes the binary: the work-group functions the command will launch, compiled here.
    std::string specializations = argv[4];
    if (const char* own = std::getenv("POCL_BINARY_SPECIALIZE_WG"); own && *own) specializations += std::string(",") + own;
    ::setenv("POCL_BINARY_SPECIALIZE_WG", specializations.c_str(), 1);
    try {
        const std::string source((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
        const ClRuntime runtime{std::optional<std::string>(argv[2])};
        const ProgramBinary binary = program_binary(runtime, build_program_source(runtime, source, argv[3], "child"));
        if (binary.empty() || !write_all(STDOUT_FILENO, reinterpret_cast<const char*>(binary.data()), binary.size()))
            return 1;
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vishist: error: %s\n", e.what());
        return 1;
    }
}

}  // namespace vh

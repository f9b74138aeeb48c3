// Output files (see output_file.hpp): resolve symlinks, write FIFOs/devices/stdout in place, regular files atomically.
#include "core/output_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.hpp"
#include "core/interrupt.hpp"

namespace vh {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxSymlinkHops = 40;  // as the kernel's MAXSYMLINKS

std::string why() { return std::strerror(errno); }

// Writes everything or returns false with errno set (EINTR retried; a short write of 0 is ENOSPC).
bool write_all(int fd, std::string_view bytes) {
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return false;
        if (n == 0) {
            errno = ENOSPC;
            return false;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return true;
}

// Closes an fd on every path out of a scope.
struct FdCloser {
    int fd;
    ~FdCloser() {
        if (fd >= 0) ::close(fd);
    }
    int release() {
        const int f = fd;
        fd = -1;
        return f;
    }
};

void write_stream(const OutputTarget& target, std::string_view bytes) {
    FdCloser fd{::open(target.resolved.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC)};
    if (fd.fd < 0) throw InputError(target.given, "cannot open for writing: " + why());
    if (!write_all(fd.fd, bytes)) throw InputError(target.given, "write failed: " + why());
    if (::close(fd.release()) != 0) throw InputError(target.given, "write failed: " + why());
}

void write_replacing(const OutputTarget& target, std::string_view bytes) {
    const fs::path& final_path = target.resolved;
    const fs::path dir = final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
    std::string temp_name = ".";  // built by appending: GCC 12 warns (-Wrestrict, falsely) on "." + string
    temp_name += final_path.filename().string();
    temp_name += ".tmp";
    temp_name += std::to_string(::getpid());
    const fs::path temp = dir / temp_name;
    // A file that exists keeps its permission bits; a new one gets 0666 less the umask, as the shell would.
    struct stat existing {};
    const bool exists = ::stat(final_path.c_str(), &existing) == 0;
    FdCloser fd{::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666)};
    if (fd.fd < 0)
        throw InputError(target.given, "cannot create a file in " + dir.string() + ": " + why() + " (nothing was written)");
    set_pending_temp_file(temp.c_str());
    const auto fail = [&](const std::string& what) {
        const std::string reason = why();
        ::close(fd.release());
        ::unlink(temp.c_str());
        set_pending_temp_file(nullptr);
        throw InputError(target.given, what + ": " + reason + " (the output was not changed)");
    };
    if (exists && ::fchmod(fd.fd, existing.st_mode & 07777) != 0) fail("cannot set permissions");
    if (!write_all(fd.fd, bytes)) fail("write failed");
    if (::fsync(fd.fd) != 0 && errno != EINVAL) fail("write failed");
    if (::close(fd.release()) != 0) fail("write failed");
    if (::rename(temp.c_str(), final_path.c_str()) != 0) fail("cannot replace " + final_path.string());
    set_pending_temp_file(nullptr);
}

}  // namespace

OutputTarget resolve_output(const std::string& path) {
    OutputTarget target;
    target.given = path;
    if (path == "-") {
        target.kind = OutputKind::StandardOutput;
        return target;
    }
    if (path.empty()) throw InputError(path, "empty output path");
    fs::path p(path);
    for (int hops = 0;; ++hops) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0) {
            if (errno != ENOENT) throw InputError(path, "cannot write: " + why());
            target.resolved = p;  // does not exist yet (possibly the target of a dangling symlink)
            target.kind = OutputKind::File;
            return target;
        }
        if (S_ISLNK(st.st_mode)) {
            if (hops >= kMaxSymlinkHops) throw InputError(path, "cannot write: too many levels of symbolic links");
            std::error_code ec;
            const fs::path link = fs::read_symlink(p, ec);
            if (ec) throw InputError(path, "cannot read the symbolic link " + p.string() + ": " + ec.message());
            p = link.is_absolute() ? link : p.parent_path() / link;
            continue;
        }
        target.resolved = p;
        if (S_ISDIR(st.st_mode)) throw InputError(path, "is a directory, not an output file");
        target.kind = S_ISREG(st.st_mode) ? OutputKind::File : OutputKind::Stream;
        return target;
    }
}

void check_output_path(const std::string& path) {
    const OutputTarget target = resolve_output(path);
    if (target.kind != OutputKind::File) return;
    const fs::path dir = target.resolved.has_parent_path() ? target.resolved.parent_path() : fs::path(".");
    // The temporary file is created in `dir`: it must be a folder we may write and enter.
    if (::faccessat(AT_FDCWD, dir.c_str(), W_OK | X_OK, AT_EACCESS) != 0)
        throw InputError(target.given, "cannot create a file in " + dir.string() + ": " + why() + " (nothing was written)");
}

void write_output_file(const std::string& path, std::string_view bytes) {
    const OutputTarget target = resolve_output(path);
    switch (target.kind) {
        case OutputKind::StandardOutput:
            std::cout.flush();  // keep the order of anything printed before
            std::fflush(stdout);
            if (!write_all(1, bytes)) throw InputError("-", "cannot write to standard output: " + why());
            return;
        case OutputKind::Stream: write_stream(target, bytes); return;
        case OutputKind::File: write_replacing(target, bytes); return;
    }
}

}  // namespace vh

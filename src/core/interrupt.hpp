// Ctrl-C (SIGINT/SIGTERM) handling: one clear line, exit status 130/143, and no half-written output file left behind.
#pragma once

namespace vh {

// Installs the handling (main calls it once, before any thread but an MPI library's starts): SIGINT and SIGTERM are
// blocked in the calling thread and the threads it starts later, and taken by one thread of their own. Also ignores
// SIGXFSZ, so a file-size limit (RLIMIT_FSIZE) makes write() fail with EFBIG, which the writers report, instead of
// killing the process. Child processes started later (PoCL runs the linker) inherit the blocked mask.
void install_interrupt_handlers();

// The temporary file being written, removed by the handler if a signal arrives before the rename
// (nullptr: none). The path is copied into a fixed buffer, so the handler only calls async-signal-safe functions.
void set_pending_temp_file(const char* path);

// Whether a progress line (core/progress.hpp) is open on a terminal: the handler then ends it before its message.
void set_open_progress_line(bool open);

}  // namespace vh

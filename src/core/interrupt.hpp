// Ctrl-C (SIGINT/SIGTERM) handling: one clear line, exit status 130/143, and no half-written output file left behind.
#pragma once

namespace vh {

// Installs the handlers (main calls it once) and ignores SIGXFSZ, so a file-size limit (RLIMIT_FSIZE) makes
// write() fail with EFBIG, which the writers report, instead of killing the process.
void install_interrupt_handlers();

// The temporary file being written, removed by the handler if a signal arrives before the rename
// (nullptr: none). The path is copied into a fixed buffer, so the handler only calls async-signal-safe functions.
void set_pending_temp_file(const char* path);

// Whether a progress line (core/progress.hpp) is open on a terminal: the handler then ends it before its message.
void set_open_progress_line(bool open);

}  // namespace vh

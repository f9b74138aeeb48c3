// The CLI's progress line: percentage, finished items, time left, drawn at most a few times a second.
#include "core/progress.hpp"

#include <algorithm>
#include <cmath>

#include "core/interrupt.hpp"

namespace vh {

std::string format_duration(double seconds) {
    const long long s = std::llround(std::max(0.0, seconds));
    char text[64];
    if (s < 60) std::snprintf(text, sizeof text, "%lld s", s);
    else if (s < 3600) std::snprintf(text, sizeof text, "%lld min %02lld s", s / 60, s % 60);
    else std::snprintf(text, sizeof text, "%lld h %02lld min", s / 3600, s / 60 % 60);
    return text;
}

std::string ProgressReporter::line(const std::string& what, const std::string& items, std::uint64_t done_items,
                                   std::uint64_t total_items, double fraction, double seconds, bool finished) {
    // Floor, so 100% is only shown once everything is done.
    const int percent = finished ? 100 : std::min(99, static_cast<int>(std::floor(fraction * 100.0)));
    std::string text = "vishist: " + what + ": " + std::to_string(percent) + "% (" + std::to_string(done_items) +
                       "/" + std::to_string(total_items) + " " + items + ")";
    if (finished) return text + " in " + format_duration(seconds);
    if (fraction > 0.0) return text + ", " + format_duration(seconds * (1.0 - fraction) / fraction) + " left";
    return text;
}

ProgressReporter::ProgressReporter(std::FILE* out, ProgressStyle style, std::string what, std::string items,
                                   std::uint64_t units_per_item, Clock::duration interval)
    : out_(out), style_(style), what_(std::move(what)), items_(std::move(items)),
      units_per_item_(units_per_item ? units_per_item : 1), interval_(interval), start_(Clock::now()) {}

ProgressReporter::~ProgressReporter() { finish(); }

void ProgressReporter::advance(std::uint64_t done, std::uint64_t total) { advance_at(done, total, Clock::now()); }

void ProgressReporter::advance_at(std::uint64_t done, std::uint64_t total, Clock::time_point now) {
    if (!started_) {
        // The clock starts with the first report: the work before it (reading, compiling) is not in the estimate.
        started_ = true;
        start_ = now;
        if (done == 0) return;
    }
    const bool finished = total > 0 && done >= total;
    // A terminal shows nothing for work shorter than one interval; lines (asked for with --progress) always come.
    if (style_ == ProgressStyle::Terminal && !drawn_ && now - start_ < interval_) return;
    if (drawn_ && !finished && now - last_draw_ < interval_) return;
    drawn_ = true;
    last_draw_ = now;
    const double fraction = total > 0 ? static_cast<double>(std::min(done, total)) / static_cast<double>(total) : 0.0;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const std::string text = line(what_, items_, std::min(done, total) / units_per_item_, total / units_per_item_,
                                  fraction, seconds, finished);
    if (style_ == ProgressStyle::Terminal) {
        std::fprintf(out_, "\r%s\033[K", text.c_str());
        line_open_ = !finished;
        if (finished) std::fputc('\n', out_);
        set_open_progress_line(line_open_);
    } else {
        std::fprintf(out_, "%s\n", text.c_str());
    }
    std::fflush(out_);
}

void ProgressReporter::finish() {
    if (!line_open_) return;
    std::fputc('\n', out_);
    std::fflush(out_);
    line_open_ = false;
    set_open_progress_line(false);
}

}  // namespace vh

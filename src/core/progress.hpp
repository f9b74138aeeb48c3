// Progress of long work: the sink that engines and searches report to, and the one stderr reporter of the CLI.
#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>

namespace vh {

// Told after each finished piece of work (a launch chunk, a histogram evaluation). An implementation may throw to
// stop the work between pieces (the API's cancellation does).
class ProgressSink {
public:
    virtual ~ProgressSink() = default;
    // `done` of `total` units of work are finished (done <= total; total stays the same during one piece of work).
    virtual void advance(std::uint64_t done, std::uint64_t total) = 0;
};

// A sink that calls a function (the API's ProgressFn, a search's progress member).
class CallbackProgress : public ProgressSink {
public:
    explicit CallbackProgress(std::function<void(std::uint64_t, std::uint64_t)> fn) : fn_(std::move(fn)) {}
    void advance(std::uint64_t done, std::uint64_t total) override {
        if (fn_) fn_(done, total);
    }

private:
    std::function<void(std::uint64_t, std::uint64_t)> fn_;
};

// How a progress line is written: rewritten in place on a terminal ("\r...\033[K"), or one line per update
// elsewhere (--progress into a file or pipe).
enum class ProgressStyle { Terminal, Lines };

// The CLI's progress line (docs/reliability.md, "Progress and Ctrl-C"):
//   vishist: WHAT: P% (D/T ITEMS), S s left
// and on the last unit "vishist: WHAT: 100% (T/T ITEMS) in S s". One item is `units_per_item` units of work (a view
// is its rays), so the percentage moves within an item and D counts finished items. Updates are drawn at most every
// `interval`, the last always; on a terminal nothing is drawn for work that ends within the first interval. The
// clock starts at the first report (advance(0, total) before the work).
class ProgressReporter : public ProgressSink {
public:
    using Clock = std::chrono::steady_clock;
    ProgressReporter(std::FILE* out, ProgressStyle style, std::string what, std::string items,
                     std::uint64_t units_per_item = 1, Clock::duration interval = std::chrono::milliseconds(250));
    ~ProgressReporter() override;
    ProgressReporter(const ProgressReporter&) = delete;
    ProgressReporter& operator=(const ProgressReporter&) = delete;

    void advance(std::uint64_t done, std::uint64_t total) override;
    // The same at time `now` (tests drive the clock).
    void advance_at(std::uint64_t done, std::uint64_t total, Clock::time_point now);
    // Ends an open terminal line (also done by the destructor).
    void finish();

    // The text of one update, without line control: what the format above says.
    static std::string line(const std::string& what, const std::string& items, std::uint64_t done_items,
                            std::uint64_t total_items, double fraction, double seconds, bool finished);

private:
    std::FILE* out_;
    ProgressStyle style_;
    std::string what_, items_;
    std::uint64_t units_per_item_;
    Clock::duration interval_;
    Clock::time_point start_, last_draw_;
    bool started_ = false, drawn_ = false, line_open_ = false;
};

// "12 s", "3 min 05 s", "2 h 10 min": a rounded duration for the progress line.
std::string format_duration(double seconds);

}  // namespace vh

// The progress line of core/progress.hpp: its text, time left, throttling, and the terminal and line styles.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/progress.hpp"

namespace vh {
namespace {

using namespace std::chrono_literals;

// Captures what a reporter writes.
struct Capture {
    std::FILE* file = std::tmpfile();
    ~Capture() { std::fclose(file); }
    std::string text() const {
        std::fflush(file);
        std::string out;
        std::rewind(file);
        for (int c; (c = std::fgetc(file)) != EOF;) out.push_back(static_cast<char>(c));
        return out;
    }
};

TEST(Progress, DurationsAreRoundedToReadableUnits) {
    EXPECT_EQ(format_duration(0.4), "0 s");
    EXPECT_EQ(format_duration(41.6), "42 s");
    EXPECT_EQ(format_duration(185.0), "3 min 05 s");
    EXPECT_EQ(format_duration(7800.0), "2 h 10 min");
    EXPECT_EQ(format_duration(-3.0), "0 s");
}

TEST(Progress, LineShowsPercentItemsAndTimeLeft) {
    // A quarter done after 10 s: 30 s left.
    EXPECT_EQ(ProgressReporter::line("histogram", "views", 18, 72, 0.25, 10.0, false),
              "vishist: histogram: 25% (18/72 views), 30 s left");
    EXPECT_EQ(ProgressReporter::line("histogram", "views", 72, 72, 1.0, 40.2, true),
              "vishist: histogram: 100% (72/72 views) in 40 s");
    EXPECT_EQ(ProgressReporter::line("render", "rows", 0, 512, 0.0, 0.0, false), "vishist: render: 0% (0/512 rows)");
    // 99.96% is not yet 100%.
    EXPECT_EQ(ProgressReporter::line("x", "items", 9, 10, 0.9996, 1.0, false), "vishist: x: 99% (9/10 items), 0 s left");
}

TEST(Progress, LinesStyleWritesOneLinePerUpdateAtMostEveryInterval) {
    Capture c;
    const auto t0 = ProgressReporter::Clock::time_point{};
    {
        // 4 views of 100 rays each; the work reports rays.
        ProgressReporter r(c.file, ProgressStyle::Lines, "histogram", "views", 100, 1s);
        r.advance_at(0, 400, t0);          // starts the clock, draws nothing
        r.advance_at(100, 400, t0 + 2s);   // drawn: 1 of 4 views after 2 s, 6 s left
        r.advance_at(150, 400, t0 + 2500ms);  // within the interval: not drawn
        r.advance_at(250, 400, t0 + 4s);   // drawn: 2 whole views done, 62%
        r.advance_at(400, 400, t0 + 4100ms);  // the last always
    }
    EXPECT_EQ(c.text(),
              "vishist: histogram: 25% (1/4 views), 6 s left\n"
              "vishist: histogram: 62% (2/4 views), 2 s left\n"
              "vishist: histogram: 100% (4/4 views) in 4 s\n");
}

TEST(Progress, TerminalStyleRewritesOneLineAndStaysQuietForShortWork) {
    const auto t0 = ProgressReporter::Clock::time_point{};
    {
        Capture quick;
        {
            ProgressReporter r(quick.file, ProgressStyle::Terminal, "render", "rows", 1, 1s);
            r.advance_at(0, 10, t0);
            r.advance_at(10, 10, t0 + 200ms);
        }
        EXPECT_EQ(quick.text(), "");
    }
    Capture c;
    {
        ProgressReporter r(c.file, ProgressStyle::Terminal, "render", "rows", 1, 1s);
        r.advance_at(0, 10, t0);
        r.advance_at(5, 10, t0 + 1s);
        r.advance_at(10, 10, t0 + 3s);
    }
    EXPECT_EQ(c.text(), "\rvishist: render: 50% (5/10 rows), 1 s left\033[K\rvishist: render: 100% (10/10 rows) in 3 s\033[K\n");
    // Work that stops early (an error) ends the open line when the reporter goes.
    Capture cut;
    {
        ProgressReporter r(cut.file, ProgressStyle::Terminal, "render", "rows", 1, 1s);
        r.advance_at(0, 10, t0);
        r.advance_at(5, 10, t0 + 1s);
    }
    EXPECT_EQ(cut.text(), "\rvishist: render: 50% (5/10 rows), 1 s left\033[K\n");
}

TEST(Progress, CallbackSinkForwardsEveryReport) {
    std::vector<std::pair<std::uint64_t, std::uint64_t>> seen;
    CallbackProgress sink([&](std::uint64_t d, std::uint64_t t) { seen.emplace_back(d, t); });
    ProgressSink& s = sink;
    s.advance(0, 3);
    s.advance(3, 3);
    EXPECT_EQ(seen, (std::vector<std::pair<std::uint64_t, std::uint64_t>>{{0, 3}, {3, 3}}));
}

}  // namespace
}  // namespace vh

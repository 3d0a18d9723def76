#pragma once
// A progress bar with the frame rate and the time left, redrawn in place on the terminal (stderr) while a
// sequence renders; silent when stderr is not a terminal (pipes, logs, tests).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace arlight::tool {

class Progress {
  public:
    /// `total` steps (0: unknown, no bar or ETA), labelled `what` ("frames").
    Progress(int total, std::string what)
        : mTotal(total), mWhat(std::move(what)), mShow(total != 1 && ::isatty(2)), mStart(Clock::now()) {}
    ~Progress() { finish(); }

    /// One more step done.
    void step() { advanceTo(mDone + 1); }

    /// `done` steps done (a count polled from work running elsewhere).
    void advanceTo(int done) {
        mDone = done;
        if (!mShow) return;
        const Clock::time_point now = Clock::now();
        // At most ten redraws a second, and always the last.
        if (mDone != mTotal && now - mLastDraw < std::chrono::milliseconds(100)) return;
        mLastDraw = now;
        const double elapsed = std::chrono::duration<double>(now - mStart).count();
        const double rate = elapsed > 0.0 ? mDone / elapsed : 0.0;
        std::string line;
        if (mTotal > 0) {
            constexpr int width = 30;
            const int filled = mDone * width / mTotal;
            line = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                   std::string(static_cast<std::size_t>(width - filled), '.') + "] ";
        }
        char buf[160];
        if (mTotal > 0) {
            const int left = rate > 0.0 ? static_cast<int>((mTotal - mDone) / rate + 0.5) : 0;
            std::snprintf(buf, sizeof buf, "%d/%d %s  %3d%%  %.2f/s  ETA %d:%02d", mDone, mTotal,
                          mWhat.c_str(), 100 * mDone / mTotal, rate, left / 60, left % 60);
        } else {
            std::snprintf(buf, sizeof buf, "%d %s  %.2f/s", mDone, mWhat.c_str(), rate);
        }
        std::fprintf(stderr, "\r%s%s\033[K", line.c_str(), buf);
        std::fflush(stderr);
        mDrawn = true;
    }

    /// Prints a line on stdout above the bar (the bar is redrawn at the next step).
    void print(const std::string& text) {
        if (mDrawn) std::fprintf(stderr, "\r\033[K");
        std::printf("%s\n", text.c_str());
        std::fflush(stdout);
        mDrawn = false;
        mLastDraw = {};
    }

    /// Ends the bar's line (also done on destruction).
    void finish() {
        if (mDrawn) std::fputc('\n', stderr);
        mDrawn = false;
    }

  private:
    using Clock = std::chrono::steady_clock;
    int mTotal, mDone = 0;
    std::string mWhat;
    bool mShow, mDrawn = false;
    Clock::time_point mStart, mLastDraw{};
};

}  // namespace arlight::tool

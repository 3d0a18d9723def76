#pragma once
// Timing helpers shared by the `arlight bench` benchmarks.

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace arlight::bench {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Median wall-clock milliseconds of f() over `runs` runs after `warmup` runs; glFinish closes each run,
/// so GPU work is included. The median, not the mean: these machines are shared, and a run that another
/// process interrupted should not move the figure.
template <class F>
double timeMs(int runs, F&& f, int warmup = 2) {
    for (int i = 0; i < warmup; ++i) f();
    glFinish();
    std::vector<double> times;
    for (int i = 0; i < std::max(runs, 1); ++i) {
        const auto t0 = Clock::now();
        f();
        glFinish();
        times.push_back(msSince(t0));
    }
    std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2),
                     times.end());
    return times[times.size() / 2];
}

}  // namespace arlight::bench

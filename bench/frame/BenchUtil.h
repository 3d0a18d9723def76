#pragma once
// Timing helpers shared by the `arlight bench` benchmarks.

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

#include "arlight/render/Renderer.h"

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

/// Median wall-clock milliseconds of each of `fs` over `runs` rounds after `warmup` rounds, the variants
/// taken in turn within each round (a, b, c, a, b, c, ...): a machine whose speed drifts over seconds
/// slows every variant alike, so their ratios hold where back-to-back medians would not.
template <class F>
std::vector<double> timeInterleavedMs(int runs, const std::vector<F>& fs, int warmup = 2) {
    for (int i = 0; i < warmup; ++i)
        for (const F& f : fs) f();
    glFinish();
    std::vector<std::vector<double>> times(fs.size());
    for (int i = 0; i < std::max(runs, 1); ++i)
        for (std::size_t k = 0; k < fs.size(); ++k) {
            const auto t0 = Clock::now();
            fs[k]();
            glFinish();
            times[k].push_back(msSince(t0));
        }
    std::vector<double> medians;
    for (std::vector<double>& t : times) {
        std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
        medians.push_back(t[t.size() / 2]);
    }
    return medians;
}

/// The time of each pass of one more run of `frame` on `r` (each pass fenced by glFinish, so that they add
/// up to about the frame; the fences cost a little).
inline render::PassTimings passTimes(render::Renderer& r, const std::function<void()>& frame) {
    r.setTiming(true);
    frame();
    render::PassTimings t = r.lastTimings();
    r.setTiming(false);
    return t;
}

}  // namespace arlight::bench

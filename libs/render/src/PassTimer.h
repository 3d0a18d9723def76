#pragma once
// Per-pass timing by name: wall-clock between two glFinish fences, and a GL timer query inside them. (A
// timer query measures next to nothing on llvmpipe, which rasterises at the flush; the fences give the
// pass's whole cost on any driver.) Off by default: the fences serialise CPU and GPU.

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "arlight/gpu/Gl.h"
#include "arlight/render/Renderer.h"

namespace arlight::render {

class PassTimer {
  public:
    /// Turns timing on or off.
    void enable(bool on) { mOn = on; }
    /// Starts timing the pass `name`.
    void begin(const std::string& name) {
        if (!mOn) return;
        glFinish();
        auto& t = mTimers[name];
        if (!t) t = std::make_unique<gpu::GpuTimer>();
        mStart = std::chrono::steady_clock::now();
        t->begin();
    }
    /// Stops timing the pass `name` and records both times (replacing the pass's last ones).
    void end(const std::string& name) {
        if (!mOn) return;
        auto& t = mTimers.at(name);
        t->end();
        glFinish();
        record(mWall, name,
               std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - mStart).count());
        record(mGpu, name, t->milliseconds());
    }
    /// The fenced wall-clock times.
    const PassTimings& wall() const { return mWall; }
    /// The timer queries' times.
    const PassTimings& gpu() const { return mGpu; }

  private:
    static void record(PassTimings& timings, const std::string& name, double ms) {
        for (PassTime& p : timings.passes)
            if (p.name == name) {
                p.ms = ms;
                return;
            }
        timings.passes.push_back({name, ms});
    }
    bool mOn = false;
    std::chrono::steady_clock::time_point mStart;
    std::map<std::string, std::unique_ptr<gpu::GpuTimer>> mTimers;
    PassTimings mWall, mGpu;
};

}  // namespace arlight::render

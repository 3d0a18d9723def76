#pragma once
// The frame benchmarks behind `arlight bench` (one file each), beside the Google Benchmark programs of the
// CPU paths (bench/BenchCpu.cpp): the one home of arlight's benchmarks. Each prints a table, or JSON, with
// the GL renderer it ran on; figures are medians of fenced wall-clock runs (BenchUtil.h).

namespace arlight::bench {

/// Options of `arlight bench ao`.
struct AoBenchOptions {
    int maxVertices = 1 << 20;
    double budgetSeconds = 30.0;
    int raytraceMaxVertices = 16384;
    bool json = false;
};
/// Runs `arlight bench ao`; returns the exit code.
int runAoBench(const AoBenchOptions& options);
/// Runs `arlight bench post` with `frames` timed frames per row; returns the exit code.
int runPostBench(int frames, bool json);
/// Runs `arlight bench lights`: extraction and projection per probe, and the frame with 0, 1, 2, 4
/// shadowed lights; returns the exit code.
int runLightsBench(int frames, int width, int height, bool json);
/// Runs `arlight bench probe`: SH projection and specular prefilter per frame, CPU and GPU, per probe size.
int runProbeBench(int frames, bool json);
/// Runs `arlight bench ar`: the full AR frame and each step's share at 1280x720 and 1920x1080.
int runArBench(int frames, bool json);
/// Runs `arlight bench frame` (Figure 13: every technique together, and each alone); returns the exit code.
int runFrameBench(int frames, bool json);
/// Runs `arlight bench ibl` (Figure 9: the frame with the SH projection redone every frame, N = 2..256).
int runIblBench(int frames, int width, int height, int samples, bool json);

}  // namespace arlight::bench

#pragma once
// The arlight command line: one function per subcommand, each registering its options on the app and
// returning the action to run once parsing succeeded.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace arlight::tool {

using Action = std::function<int()>;

/// `arlight render`: draws a scene to PNG (display-encoded) or EXR (linear HDR).
Action addRenderCommand(CLI::App& app);
/// `arlight sh`: prints SH radiance and irradiance coefficients of an environment as JSON.
Action addShCommand(CLI::App& app);
/// `arlight probe convert`: converts an environment between projections.
Action addProbeCommand(CLI::App& app);
/// `arlight ao`: per-vertex ambient occlusion of a mesh (surfels on CPU/GPU, or Embree ray tracing).
Action addAoCommand(CLI::App& app);
/// `arlight pose`: the camera's pose from a chessboard or an ArUco marker in a picture.
Action addPoseCommand(CLI::App& app);
/// `arlight view`: the interactive viewer (GLFW window, Dear ImGui panel).
Action addViewCommand(CLI::App& app);
/// `arlight tonemap`: the post chain on an HDR image.
Action addTonemapCommand(CLI::App& app);
/// `arlight diff`: PSNR and a difference picture of two pictures.
Action addDiffCommand(CLI::App& app);

/// `arlight bench ibl|ao|post|lights|probe|ar`: the paper's Figures 9 and 10 on this machine, the post chain,
/// the lights.
Action addBenchCommand(CLI::App& app);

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
/// Runs `arlight bench frame` (Figure 13: every technique together, and each alone); returns the exit code.
int runFrameBench(int frames, bool json);
int runArBench(int frames, bool json);

}  // namespace arlight::tool

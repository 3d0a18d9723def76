#pragma once
// The arlight command line: one file per subcommand (commands/, commands/probe/, viewer/), each with a
// function that registers its options on the app and returns the action to run once parsing succeeded;
// commands() is the registry main() builds the app from.

#include <CLI/CLI.hpp>
#include <functional>
#include <span>
#include <string>

namespace arlight::tool {

using Action = std::function<int()>;

/// `arlight render`: draws a scene to PNG (display-encoded) or EXR (linear HDR).
Action addRenderCommand(CLI::App& app);
/// `arlight sh`: prints SH radiance and irradiance coefficients of an environment as JSON.
Action addShCommand(CLI::App& app);
/// `arlight probe ...`: light-probe tools (convert, lights, irradiance, merge, unwrap, bake, from-arcore).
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

/// `arlight bench ibl|ao|post|lights|probe|ar|frame`: the benchmarks of bench/frame on this machine.
Action addBenchCommand(CLI::App& app);
/// `arlight settings`: the reference of every declared setting (docs/scene-format.md, docs/viewer.md).
Action addSettingsCommand(CLI::App& app);

/// One subcommand: its name and the function that registers it.
struct Command {
    const char* name;
    Action (*add)(CLI::App& app);
};

/// Every subcommand, in the order `arlight --help` lists them.
std::span<const Command> commands();

}  // namespace arlight::tool

// `arlight view`: the command's options (Viewer.h).
#include <filesystem>
#include <memory>

#include "../Commands.h"
#include "Viewer.h"
#include "arlight/core/Error.h"

namespace arlight::tool {
namespace fs = std::filesystem;

Action addViewCommand(CLI::App& app) {
    auto o = std::make_shared<ViewOptions>();
    CLI::App* cmd =
        app.add_subcommand("view",
                           "Open the interactive viewer: the scene in a window (GLFW; under xvfb-run where "
                           "there is no display),\n"
                           "an orbit/pan/zoom camera and a panel of every technique (docs/viewer.md)");
    cmd->add_option(
        "input", o->input,
        "A scene (.json) or a model (.obj, .gltf, .glb, shown in the demo's scene); default: the demo scene");
    cmd->add_option("--env", o->env, "Environment file (overrides the scene)");
    cmd->add_option("--background", o->background,
                    "A photograph or a video behind the object (AR; the frame takes its size)");
    cmd->add_option("--intrinsics", o->intrinsics,
                    "The plate's OpenCV calibration (YAML or XML); a distorted plate is undistorted");
    cmd->add_option("--width", o->width, "Window width (default 1280, or the scene's size for a scene file)")
        ->check(CLI::Range(16, 16384));
    cmd->add_option("--height", o->height, "Window height (default 720, or the scene's)")
        ->check(CLI::Range(16, 16384));
    cmd->add_option("--frames", o->frames,
                    "Render N frames on the scene's clock and exit (with --screenshot: save the last)")
        ->check(CLI::Range(1, 1000000));
    cmd->add_option("--screenshot", o->screenshot,
                    "PNG the screenshot key (S) writes, and the last frame with --frames");
    cmd->add_option("--window-shot", o->windowShot,
                    "With --frames: also save the whole window, panel included, as this PNG");
    cmd->add_option("--set", o->sets,
                    "NAME=VALUE: set a panel control at start (repeatable; docs/viewer.md lists them)")
        ->allow_extra_args(false);
    cmd->add_option("--at", o->at,
                    "FRAME:ACTION=ARG: at that frame, resize=WxH, drop=PATH (as if dropped), set=NAME=VALUE "
                    "or key=S|R|H|ESC")
        ->allow_extra_args(false);
    return [o]() {
        if (!o->screenshot.empty()) {
            const fs::path p = o->screenshot;
            if (p.extension() != ".png") fail(p.string(), "the screenshot must be a .png");
            const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
            if (!fs::is_directory(dir))
                fail(p.string(), "cannot write: folder '" + dir.string() + "' does not exist");
        }
        Viewer viewer(*o);
        return viewer.run();
    };
}

}  // namespace arlight::tool

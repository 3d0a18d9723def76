#pragma once
// `arlight view`: the interactive viewer. A GLFW window (X11; Xvfb where there is no display) showing
// the scene through the same render::Renderer and scene loading as `arlight render`, an orbit / pan /
// zoom camera, and a Dear ImGui panel that turns each technique on and off and sets its parameters.
//
// The panel's controls are the scene's declared settings (render/SceneFile.h, core/Settings.h) plus a few
// of the viewer's own (Controls.cpp): `--set NAME=VALUE` sets one at start, `--at FRAME:set=NAME=VALUE`
// later, by its control name ("bloom") or its scene key ("post.bloom"), so scripts and tests drive the
// same state the widgets do. `--frames N --screenshot OUT.png` renders N frames on the scene's clock
// (frame k at time k / fps, as `arlight render` does) and saves the last.
//
//   Viewer.cpp   loading, dropping files, the frame loop      Controls.cpp  --set and the renderer's state
//   Panel.cpp    the ImGui panel                              Input.cpp     mouse and keys
//   Script.cpp   --at events                                  ViewCommand.cpp  the command's options

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "arlight/core/Settings.h"
#include "arlight/render/Renderer.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"
#include "arlight/sources/SceneSources.h"

struct GLFWwindow;

namespace arlight::tool {

struct ViewOptions {
    std::string input, env, background, intrinsics, screenshot, windowShot;
    int width = 0, height = 0, frames = 0;
    std::vector<std::string> sets, at;
};

/// The panel's state: the scene's settings that the widgets and `--set` change, and the viewer's own,
/// kept across a change of model or environment.
struct Controls {
    render::SceneDesc desc;
    float spinDegPerSecond = 0.0f;  ///< the environment turns by this much a second
    bool animate = true;            ///< a deforming mesh moves
    bool panel = true;              ///< the panel is shown
};

/// The viewer's own controls (sh, env.spin, animate, panel), declared like the scene's.
const settings::Schema<Controls>& viewerControls();

struct ScriptEvent {
    int frame = 0;
    std::string action, argument;
};

/// Parses `--at FRAME:ACTION=ARGUMENT` events; throws Error.
std::vector<ScriptEvent> parseScript(const std::vector<std::string>& at);

bool isModelFile(const std::filesystem::path& p);
bool isImageFile(const std::filesystem::path& p);

class Viewer {
  public:
    explicit Viewer(ViewOptions o) : mOptions(std::move(o)) {}
    ~Viewer();
    int run();

  private:
    // Loading (Viewer.cpp).
    render::SceneDesc describe(const std::string& input) const;
    void load(const render::SceneDesc& desc, bool keepControls, const std::string& what);
    void drop(const std::vector<std::string>& paths);
    void dropOne(const std::filesystem::path& p);
    void setStatus(const std::string& text, bool error);
    void openWindow(int width, int height);
    void listChoices();
    void drawFrame(int frame, float dt, double clock, double real);
    // State (Controls.cpp).
    void applyControls();
    void applySetting(const std::string& assignment);
    void resetCamera() { mCamera = mScene.camera; }
    // Frame.
    void renderSize(int& w, int& h) const;
    void drawPanel();  // Panel.cpp
    void screenshot(const std::filesystem::path& path);
    void windowShot(int fw, int fh);
    void runScript(int frame);  // Script.cpp
    // Input (Input.cpp).
    void installCallbacks();
    void onMouseButton(int button, int action);
    void onCursor(double x, double y);
    void onScroll(double dy);
    void onKey(int key, int action);

    ViewOptions mOptions;
    GLFWwindow* mWindow = nullptr;
    bool mImGui = false;
    render::SceneDesc mDesc;
    std::unique_ptr<sources::SceneSources> mSources;
    bool mSourcesEnded = false;
    render::Scene mScene;
    std::unique_ptr<render::Renderer> mRenderer;
    Controls mControls;
    bool mDirty = true;
    render::Camera mCamera;
    int mDragButton = -1;
    double mLastX = 0, mLastY = 0;
    std::string mStatus;
    bool mStatusError = false;
    std::vector<std::filesystem::path> mEnvChoices, mModelChoices;
    std::vector<ScriptEvent> mScript;
    int mScreenshots = 0;
    double mFrameMs = 0.0;
    bool mPassesShown = false;
    render::PassTimings mWall, mGpu;
    std::string mGlRenderer;
};

}  // namespace arlight::tool

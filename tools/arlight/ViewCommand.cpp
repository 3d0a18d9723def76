// `arlight view`: the interactive viewer. A GLFW window (X11; Xvfb where there is no display) showing
// the scene through the same render::Renderer and scene loading as `arlight render`, an orbit / pan /
// zoom camera, and a Dear ImGui panel that turns each technique on and off and sets its parameters.
//
// Every panel control has a name (`--set NAME=VALUE` sets it at start, `--at FRAME:set=NAME=VALUE` later),
// so scripts and tests drive the same state the widgets do. `--frames N --screenshot OUT.png` renders N
// frames on the scene's clock (frame k at time k / fps, as `arlight render` does) and saves the last.
#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>
// GLFW after epoxy (which provides the GL declarations).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "Commands.h"
#include "SceneSources.h"
#include "arlight/capture/Video.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/core/Math.h"
#include "arlight/envmap/EnvMap.h"
#include "arlight/io/ImageIO.h"
#include "arlight/io/SceneFile.h"
#include "arlight/render/Scene.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {

struct ViewOptions {
    std::string input, env, background, intrinsics, screenshot, windowShot;
    int width = 0, height = 0, frames = 0;
    std::vector<std::string> sets, at;
};

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool isModelFile(const fs::path& p) {
    const std::string e = lower(p.extension().string());
    return e == ".obj" || e == ".gltf" || e == ".glb";
}

bool isImageFile(const fs::path& p) {
    const std::string e = lower(p.extension().string());
    return e == ".exr" || e == ".hdr" || e == ".png" || e == ".jpg" || e == ".jpeg";
}

// The panel's state: what the widgets and `--set` change, kept across a change of model or environment.
struct Controls {
    int shSamples = 0;  // 0: exact projection; else the uniform N x N grid
    render::AoOptions ao;
    render::ShadowSettings shadows;
    bool materialOn = false;
    render::MaterialOverride material;
    bool postOn = false;
    post::PostSettings post;
    float brighten = 0.6f, darken = 0.25f;
    float exposureEv = 0.0f;  // without the post chain: the display's exposure
    float rotationDeg = 0.0f, spinDegPerSecond = 0.0f, intensity = 1.0f;
    bool animate = true;
    bool panel = true;

    static Controls from(const render::Scene& s) {
        Controls c;
        c.shSamples = s.shMethod == render::ShMethod::Exact ? 0 : s.shSamples;
        c.ao = s.ao;
        c.shadows = s.shadows;
        c.materialOn = s.material.has_value();
        if (s.material) c.material = *s.material;
        c.postOn = s.post.has_value();
        if (s.post) {
            c.post = *s.post;
        } else {
            c.post.bloom.mode = post::BloomMode::Paper;
        }
        c.brighten = s.brighten, c.darken = s.darken;
        c.exposureEv = s.exposure;
        c.rotationDeg = static_cast<float>(s.environmentSettings.rotation * 180.0 / PI);
        c.intensity = s.environmentSettings.intensity;
        return c;
    }
};

struct ScriptEvent {
    int frame = 0;
    std::string action, argument;
};

class Viewer {
  public:
    explicit Viewer(ViewOptions o) : mOptions(std::move(o)) {}
    ~Viewer();
    int run();

  private:
    // Loading.
    io::SceneDesc describe(const std::string& input) const;
    void load(const io::SceneDesc& desc, bool keepControls, const std::string& what);
    void drop(const std::vector<std::string>& paths);
    void setStatus(const std::string& text, bool error);
    // State.
    void applyControls();
    void applySetting(const std::string& assignment);
    void resetCamera() { mCamera = mScene.camera; }
    // Frame.
    void renderSize(int& w, int& h) const;
    void drawPanel();
    void screenshot(const fs::path& path);
    void runScript(int frame);
    // Input.
    void onMouseButton(int button, int action);
    void onCursor(double x, double y);
    void onScroll(double dy);
    void onKey(int key, int action);

    ViewOptions mOptions;
    GLFWwindow* mWindow = nullptr;
    bool mImGui = false;
    io::SceneDesc mDesc;
    std::unique_ptr<SceneSources> mSources;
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
    std::vector<fs::path> mEnvChoices, mModelChoices;
    std::vector<ScriptEvent> mScript;
    int mScreenshots = 0;
    double mFrameMs = 0.0;
    bool mPassesShown = false;
    render::PassTimings mWall, mGpu;
    std::string mGlRenderer;
};

Viewer::~Viewer() {
    mRenderer.reset();
    if (mImGui) {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    if (mWindow) glfwDestroyWindow(mWindow);
    glfwTerminate();
}

io::SceneDesc Viewer::describe(const std::string& input) const {
    const fs::path demo = assetDirectory() / "scenes" / "demo.json";
    if (input.empty()) return io::readSceneFile(demo);
    const fs::path p = input;
    if (lower(p.extension().string()) == ".json") return io::readSceneFile(p);
    if (isModelFile(p)) {
        io::SceneDesc d = io::readSceneFile(demo);
        if (!fs::exists(p)) fail(p.string(), "cannot open: no such file");
        d.model.file = fs::absolute(p);
        return d;
    }
    fail(p.string(), "not a scene (.json) or a model (.obj, .gltf, .glb)");
}

void Viewer::setStatus(const std::string& text, bool error) {
    mStatus = text;
    mStatusError = error;
    if (error) log::warn(text);
}

// Loads a description into a new scene; on failure the current scene stays and the panel says why.
void Viewer::load(const io::SceneDesc& desc, bool keepControls, const std::string& what) {
    render::Scene scene;
    std::unique_ptr<SceneSources> sources;
    io::SceneDesc d = desc;
    try {
        // The same sources and loading as `arlight render`: video plates, calibrations, poses, matches.
        sources = std::make_unique<SceneSources>(d, 0, false);
        scene = sources->load(d);
    } catch (const Error& e) {
        if (!mRenderer) throw;  // nothing to keep yet
        setStatus(e.what(), true);
        return;
    }
    const bool first = !mRenderer;
    mDesc = d;
    mSources = std::move(sources);
    mSourcesEnded = false;
    mScene = std::move(scene);
    if (first) mRenderer = std::make_unique<render::Renderer>();
    int w = 0, h = 0;
    renderSize(w, h);
    mScene.width = w, mScene.height = h;
    render::applyScene(*mRenderer, mScene);
    if (!keepControls) {
        mControls = Controls::from(mScene);
        mControls.panel = first ? true : mControls.panel;
    }
    mDirty = true;
    resetCamera();
    if (!first) setStatus("loaded " + what, false);
}

void Viewer::drop(const std::vector<std::string>& paths) {
    for (const std::string& s : paths) {
        const fs::path p = s;
        io::SceneDesc d = mDesc;
        if (!fs::exists(p)) {
            setStatus(p.string() + ": cannot open: no such file", true);
        } else if (lower(p.extension().string()) == ".json") {
            try {
                d = io::readSceneFile(p);
            } catch (const Error& e) {
                setStatus(e.what(), true);
                continue;
            }
            load(d, false, p.filename().string());
        } else if (isModelFile(p)) {
            d.model.file = fs::absolute(p);
            load(d, true, p.filename().string());
            if (!mStatusError &&
                std::find(mModelChoices.begin(), mModelChoices.end(), d.model.file) == mModelChoices.end())
                mModelChoices.push_back(d.model.file);
        } else if (capture::isVideoFile(p) || (isImageFile(p) && mWindow &&
                                               (glfwGetKey(mWindow, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                                                glfwGetKey(mWindow, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS))) {
            // A video, or a picture dropped with Shift held: the background plate (AR).
            d.background.file = fs::absolute(p);
            d.background.intrinsics.clear();  // a calibration belongs to its own plate
            d.background.board = {};
            if (!d.post.present) d.post.enabled = false;
            load(d, true, p.filename().string());
        } else if (isImageFile(p)) {
            d.environment.file = fs::absolute(p);
            d.environment.projection = "auto";
            load(d, true, p.filename().string());
            if (!mStatusError &&
                std::find(mEnvChoices.begin(), mEnvChoices.end(), d.environment.file) == mEnvChoices.end())
                mEnvChoices.push_back(d.environment.file);
        } else {
            setStatus(p.string() +
                          ": not a scene (.json), a model (.obj, .gltf, .glb), an environment (.exr, .hdr, "
                          ".png, .jpg) or a video",
                      true);
        }
    }
}

// Pushes the panel's state to the renderer (cheap setters only; the AO and maps redo themselves when
// their inputs change).
void Viewer::applyControls() {
    if (!mDirty) return;
    mDirty = false;
    render::Renderer& r = *mRenderer;
    const Controls& c = mControls;
    r.setShProjection(c.shSamples == 0 ? render::ShMethod::Exact : render::ShMethod::Uniform,
                      std::max(1, c.shSamples), mScene.shWindow);
    r.setAmbientOcclusion(c.ao);
    r.setShadows(c.shadows);
    r.setMaterialOverride(c.materialOn ? std::optional<render::MaterialOverride>(c.material)
                                       : mScene.material);
    r.setPost(c.postOn ? std::optional<post::PostSettings>(c.post) : std::nullopt, c.brighten, c.darken);
    mScene.environmentSettings.rotation = static_cast<float>(c.rotationDeg * PI / 180.0);
    mScene.environmentSettings.intensity = std::max(1e-6f, c.intensity);  // (the automatic match scales it)
    r.setEnvironmentRotation(mScene.environmentSettings.rotation);
    r.setEnvironmentIntensity(mScene.environmentSettings.intensity);
}

// NAME=VALUE for one control (the names are the panel's, docs/viewer.md lists them).
void Viewer::applySetting(const std::string& assignment) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos) throw Error("--set: expected NAME=VALUE, got '" + assignment + "'");
    const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
    Controls& c = mControls;
    const auto onOff = [&]() {
        if (value != "on" && value != "off")
            throw Error("--set " + key + ": expected on or off, got '" + value + "'");
        return value == "on";
    };
    const auto number = [&](float lo, float hi) {
        char* end = nullptr;
        const float f = std::strtof(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0' || !(f >= lo && f <= hi))
            throw Error("--set " + key + ": expected a number from " + std::to_string(lo) + " to " +
                        std::to_string(hi) + ", got '" + value + "'");
        return f;
    };
    if (key == "sh") {
        c.shSamples = value == "exact" ? 0 : static_cast<int>(number(1, 256));
    } else if (key == "ao") {
        c.ao.enabled = onOff();
    } else if (key == "ao.method") {
        c.ao.settings.method = ao::parseMethod(value);
    } else if (key == "ao.passes") {
        c.ao.settings.passes = static_cast<int>(number(1, 3));
    } else if (key == "shadows") {
        c.shadows.lights = static_cast<int>(number(0, render::kMaxShadowedLights));
    } else if (key == "post") {
        c.postOn = onOff();
    } else if (key == "exposure") {
        if (value != "auto" && value != "manual")
            throw Error("--set exposure: expected auto or manual, got '" + value + "'");
        c.post.exposure.manual = value == "manual";
    } else if (key == "key") {
        c.post.exposure.key = number(0.001f, 10.0f);
    } else if (key == "ev") {
        c.post.exposure.ev = number(-20, 20);
        c.exposureEv = c.post.exposure.ev;
    } else if (key == "adapt.brighten") {
        c.brighten = number(0.001f, 100.0f);
    } else if (key == "adapt.darken") {
        c.darken = number(0.001f, 100.0f);
    } else if (key == "bloom") {
        c.post.bloom.mode = post::parseBloomMode(value);
    } else if (key == "bloom.strength") {
        c.post.bloom.strength = number(0, 10);
        c.post.bloom.weight = std::min(1.0f, c.post.bloom.strength * 0.04f / 0.3f);
    } else if (key == "glare") {
        const post::GlareSettings g = post::glarePreset(post::parseGlarePreset(value));
        const float strength = c.post.glare.strength;
        c.post.glare = g;
        c.post.glare.strength = strength;
    } else if (key == "material") {
        c.materialOn = onOff();
    } else if (key == "material.albedo") {
        glm::vec3 a;
        if (std::sscanf(value.c_str(), "%f,%f,%f", &a.x, &a.y, &a.z) != 3)
            throw Error("--set material.albedo: expected R,G,B, got '" + value + "'");
        c.material.baseColor = glm::clamp(a, 0.0f, 1.0f);
        c.materialOn = true;
    } else if (key == "material.roughness") {
        c.material.roughness = number(0, 1);
        c.materialOn = true;
    } else if (key == "material.metallic") {
        c.material.metallic = number(0, 1);
        c.materialOn = true;
    } else if (key == "env.rotation") {
        c.rotationDeg = number(-3600, 3600);
    } else if (key == "env.spin") {
        c.spinDegPerSecond = number(-3600, 3600);
    } else if (key == "env.intensity") {
        c.intensity = number(1e-6f, 1e6f);
    } else if (key == "animate") {
        c.animate = onOff();
    } else if (key == "panel") {
        c.panel = onOff();
    } else {
        throw Error("--set: unknown control '" + key + "' (see docs/viewer.md)");
    }
    mDirty = true;
}

// The frame the renderer draws: the plate's size in AR, else the window's framebuffer.
void Viewer::renderSize(int& w, int& h) const {
    if (mScene.plate) {
        w = mScene.plate->width(), h = mScene.plate->height();
        return;
    }
    glfwGetFramebufferSize(mWindow, &w, &h);
    w = std::max(1, w), h = std::max(1, h);
}

void Viewer::screenshot(const fs::path& path) {
    io::writePngRgba8(path, mScene.width, mScene.height, mRenderer->readDisplay(mControls.exposureEv));
    std::printf("%s\n", fs::absolute(path).string().c_str());
    std::fflush(stdout);
}

void Viewer::onMouseButton(int button, int action) {
    if (mImGui && ImGui::GetIO().WantCaptureMouse && action == GLFW_PRESS) return;
    if (action == GLFW_PRESS) {
        mDragButton = button;
        glfwGetCursorPos(mWindow, &mLastX, &mLastY);
    } else if (button == mDragButton) {
        mDragButton = -1;
    }
}

void Viewer::onCursor(double x, double y) {
    const float dx = static_cast<float>(x - mLastX), dy = static_cast<float>(y - mLastY);
    mLastX = x, mLastY = y;
    if (mDragButton < 0) return;
    render::Camera& c = mCamera;
    const glm::vec3 up = glm::normalize(c.up);
    glm::vec3 offset = c.position - c.target;
    const float distance = glm::length(offset);
    if (mDragButton == GLFW_MOUSE_BUTTON_LEFT) {
        // Orbit: yaw about the up axis, pitch about the camera's right axis, never over the pole.
        const glm::vec3 right = glm::normalize(glm::cross(-offset, up));
        offset = glm::vec3(glm::rotate(glm::mat4(1.0f), -0.008f * dx, up) * glm::vec4(offset, 0.0f));
        const glm::vec3 pitched =
            glm::vec3(glm::rotate(glm::mat4(1.0f), -0.008f * dy, right) * glm::vec4(offset, 0.0f));
        if (std::abs(glm::dot(glm::normalize(pitched), up)) < 0.995f) offset = pitched;
        c.position = c.target + offset;
    } else {
        // Pan: target and camera move together in the view plane, as far as the cursor moved at the target.
        const glm::vec3 forward = glm::normalize(-offset), right = glm::normalize(glm::cross(forward, up)),
                        camUp = glm::cross(right, forward);
        int h = 1;
        glfwGetWindowSize(mWindow, nullptr, &h);
        const float perPixel = 2.0f * distance * std::tan(0.5f * c.fovY) / static_cast<float>(std::max(1, h));
        const glm::vec3 move = (-dx * right + dy * camUp) * perPixel;
        c.position += move;
        c.target += move;
    }
}

void Viewer::onScroll(double dy) {
    if (mImGui && ImGui::GetIO().WantCaptureMouse) return;
    render::Camera& c = mCamera;
    const glm::vec3 offset = c.position - c.target;
    c.position = c.target + offset * static_cast<float>(std::pow(0.9, dy));
}

void Viewer::onKey(int key, int action) {
    if (action != GLFW_PRESS) return;
    if (mImGui && ImGui::GetIO().WantCaptureKeyboard) return;
    if (key == GLFW_KEY_S || key == GLFW_KEY_F12) {
        char name[64];
        std::snprintf(name, sizeof name, "arlight-view-%04d.png", mScreenshots++);
        screenshot(mOptions.screenshot.empty() ? fs::path(name) : fs::path(mOptions.screenshot));
    } else if (key == GLFW_KEY_R) {
        resetCamera();
    } else if (key == GLFW_KEY_H || key == GLFW_KEY_TAB) {
        mControls.panel = !mControls.panel;
    } else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
        glfwSetWindowShouldClose(mWindow, GLFW_TRUE);
    }
}

void Viewer::runScript(int frame) {
    for (const ScriptEvent& e : mScript) {
        if (e.frame != frame) continue;
        if (e.action == "resize") {
            int w = 0, h = 0;
            char x = 0;
            if (std::sscanf(e.argument.c_str(), "%d%c%d", &w, &x, &h) != 3 || w < 1 || h < 1)
                throw Error("--at resize: expected WxH, got '" + e.argument + "'");
            glfwSetWindowSize(mWindow, w, h);
        } else if (e.action == "drop") {
            drop({e.argument});
        } else if (e.action == "set") {
            applySetting(e.argument);
        } else if (e.action == "key") {
            const std::map<std::string, int> keys = {
                {"S", GLFW_KEY_S}, {"R", GLFW_KEY_R}, {"H", GLFW_KEY_H}, {"ESC", GLFW_KEY_ESCAPE}};
            const auto it = keys.find(e.argument);
            if (it == keys.end()) throw Error("--at key: one of S, R, H, ESC, got '" + e.argument + "'");
            onKey(it->second, GLFW_PRESS);
        }
    }
}

void Viewer::drawPanel() {
    Controls& c = mControls;
    bool changed = false;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(340, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("arlight");
    ImGui::Text("%.1f ms  %.1f FPS  %dx%d", mFrameMs, mFrameMs > 0 ? 1000.0 / mFrameMs : 0.0, mScene.width,
                mScene.height);
    ImGui::TextDisabled("%s", mGlRenderer.c_str());
    if (!mStatus.empty()) {
        if (mStatusError) {
            ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.35f, 0.3f, 1.0f));
            ImGui::TextWrapped("%s", mStatus.c_str());
            ImGui::PopStyleColor();
        } else {
            ImGui::TextWrapped("%s", mStatus.c_str());
        }
    }
    mPassesShown = ImGui::CollapsingHeader("Passes (ms: fenced wall clock / GL timer query)");
    if (mPassesShown) {
        const std::pair<const char*, double render::PassTimings::*> rows[] = {
            {"SH projection", &render::PassTimings::projectionMs},
            {"ambient occlusion", &render::PassTimings::aoMs},
            {"shadow maps", &render::PassTimings::shadowMs},
            {"background", &render::PassTimings::backgroundMs},
            {"object and ground", &render::PassTimings::objectMs},
            {"MSAA resolve", &render::PassTimings::resolveMs},
            {"post chain", &render::PassTimings::postMs}};
        for (const auto& [name, slot] : rows)
            ImGui::Text("%-18s %7.2f / %7.2f", name, mWall.*slot, mGpu.*slot);
    }
    if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
        const auto picker = [&](const char* label, std::vector<fs::path>& choices, const fs::path& current,
                                auto&& pick) {
            const std::string shown = current.empty() ? std::string("(none)") : current.filename().string();
            if (ImGui::BeginCombo(label, shown.c_str())) {
                for (const fs::path& p : choices)
                    if (ImGui::Selectable(p.filename().string().c_str(), p == current)) pick(p);
                ImGui::EndCombo();
            }
        };
        picker("environment", mEnvChoices, mDesc.environment.file,
               [&](const fs::path& p) { drop({p.string()}); });
        picker("model", mModelChoices, mDesc.model.file, [&](const fs::path& p) { drop({p.string()}); });
        ImGui::TextDisabled(
            "drop a scene, model or probe on the window\n(a video, or a picture with Shift: the background)");
        if (ImGui::Button("reset camera (R)")) resetCamera();
        ImGui::SameLine();
        if (ImGui::Button("screenshot (S)")) onKey(GLFW_KEY_S, GLFW_PRESS);
    }
    if (ImGui::CollapsingHeader("Environment", ImGuiTreeNodeFlags_DefaultOpen)) {
        changed |= ImGui::SliderFloat("rotation (deg)", &c.rotationDeg, -180.0f, 180.0f);
        ImGui::SliderFloat("spin (deg/s)", &c.spinDegPerSecond, -90.0f, 90.0f);
        changed |=
            ImGui::SliderFloat("intensity", &c.intensity, 0.05f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
        const char* shItems[] = {"exact", "2x2", "8x8", "16x16", "32x32"};
        const int shValues[] = {0, 2, 8, 16, 32};
        int sh = 0;
        for (int i = 0; i < 5; ++i)
            if (shValues[i] == c.shSamples) sh = i;
        if (ImGui::Combo("SH projection", &sh, shItems, 5)) c.shSamples = shValues[sh], changed = true;
        changed |= ImGui::SliderInt("shadowed lights", &c.shadows.lights, 0, render::kMaxShadowedLights);
    }
    if (ImGui::CollapsingHeader("Ambient occlusion", ImGuiTreeNodeFlags_DefaultOpen)) {
        changed |= ImGui::Checkbox("AO", &c.ao.enabled);
        int method = c.ao.settings.method == ao::Method::Tree ? 1 : 0;
        const char* methods[] = {"pairs O(n^2)", "tree O(n log n)"};
        if (ImGui::Combo("method", &method, methods, 2))
            c.ao.settings.method = method ? ao::Method::Tree : ao::Method::Pairs, changed = true;
        changed |= ImGui::SliderInt("passes", &c.ao.settings.passes, 1, 3);
        if (mScene.deformation.kind != render::DeformKind::None)
            ImGui::Checkbox("animate the mesh", &c.animate);
    }
    if (ImGui::CollapsingHeader("Material", ImGuiTreeNodeFlags_DefaultOpen)) {
        changed |= ImGui::Checkbox("override the model's", &c.materialOn);
        changed |= ImGui::ColorEdit3("albedo", &c.material.baseColor.x);
        changed |= ImGui::SliderFloat("roughness", &c.material.roughness, 0.0f, 1.0f);
        changed |= ImGui::SliderFloat("metallic", &c.material.metallic, 0.0f, 1.0f);
    }
    if (ImGui::CollapsingHeader("Lens and exposure", ImGuiTreeNodeFlags_DefaultOpen)) {
        changed |= ImGui::Checkbox("post chain", &c.postOn);
        int mode = c.post.exposure.manual ? 1 : 0;
        const char* modes[] = {"auto (Reinhard key)", "manual (EV)"};
        if (ImGui::Combo("exposure", &mode, modes, 2)) c.post.exposure.manual = mode == 1, changed = true;
        float key = c.post.exposure.key.value_or(0.18f);
        if (ImGui::SliderFloat("key", &key, 0.02f, 1.0f)) c.post.exposure.key = key, changed = true;
        if (ImGui::SliderFloat("EV", &c.post.exposure.ev, -8.0f, 8.0f))
            c.exposureEv = c.post.exposure.ev, changed = true;
        changed |= ImGui::SliderFloat("adapt up (s)", &c.brighten, 0.01f, 5.0f);
        changed |= ImGui::SliderFloat("adapt down (s)", &c.darken, 0.01f, 5.0f);
        int bloom = static_cast<int>(c.post.bloom.mode);
        const char* blooms[] = {"off", "paper", "modern"};
        if (ImGui::Combo("bloom", &bloom, blooms, 3))
            c.post.bloom.mode = static_cast<post::BloomMode>(bloom), changed = true;
        changed |= ImGui::SliderFloat("bloom strength", &c.post.bloom.strength, 0.0f, 2.0f);
        int glare = 0;
        const char* glares[] = {"off", "cross", "snow", "sunny"};
        glare = static_cast<int>(c.post.glare.preset);
        if (ImGui::Combo("glare", &glare, glares, 4)) {
            const float strength = c.post.glare.strength;
            c.post.glare = post::glarePreset(static_cast<post::GlarePreset>(glare));
            c.post.glare.strength = strength;
            changed = true;
        }
        changed |= ImGui::SliderFloat("glare strength", &c.post.glare.strength, 0.0f, 1.0f);
    }
    ImGui::TextDisabled(
        "drag: orbit  right/middle: pan  wheel: zoom\nS: screenshot  R: reset  H: panel  Esc: quit");
    ImGui::End();
    if (changed) mDirty = true;
}

int Viewer::run() {
    for (const std::string& a : mOptions.at) {
        ScriptEvent e;
        const std::size_t colon = a.find(':'), eq = a.find('=', colon == std::string::npos ? 0 : colon);
        if (colon == std::string::npos || eq == std::string::npos)
            throw Error("--at: expected FRAME:ACTION=ARGUMENT, got '" + a + "'");
        e.frame = std::atoi(a.substr(0, colon).c_str());
        e.action = a.substr(colon + 1, eq - colon - 1);
        e.argument = a.substr(eq + 1);
        if (e.action != "resize" && e.action != "drop" && e.action != "set" && e.action != "key")
            throw Error("--at: the action is resize, drop, set or key, got '" + e.action + "'");
        mScript.push_back(e);
    }
    io::SceneDesc desc = describe(mOptions.input);
    if (!mOptions.env.empty())
        desc.environment.file = fs::absolute(mOptions.env), desc.environment.projection = "auto";
    if (!mOptions.background.empty()) {
        desc.background.file = fs::absolute(mOptions.background);
        if (!desc.post.present) desc.post.enabled = false;
    }
    if (!mOptions.intrinsics.empty()) desc.background.intrinsics = fs::absolute(mOptions.intrinsics);
    const int width =
        mOptions.width ? mOptions.width
                       : (mOptions.input.empty() || isModelFile(mOptions.input) ? 1280 : desc.output.width);
    const int height =
        mOptions.height ? mOptions.height
                        : (mOptions.input.empty() || isModelFile(mOptions.input) ? 720 : desc.output.height);

    glfwSetErrorCallback([](int, const char* message) { log::debug(std::string("GLFW: ") + message); });
    if (!glfwInit())
        throw Error("view: cannot open a window: no display (set DISPLAY, or run under xvfb-run)");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    mWindow = glfwCreateWindow(width, height, "arlight", nullptr, nullptr);
    if (!mWindow) {
        // GLX may be missing where EGL is not.
        glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_EGL_CONTEXT_API);
        mWindow = glfwCreateWindow(width, height, "arlight", nullptr, nullptr);
    }
    if (!mWindow) throw Error("view: cannot create an OpenGL 4.5 core window (GLX or EGL)");
    glfwMakeContextCurrent(mWindow);
    glfwSwapInterval(mOptions.frames > 0 ? 0 : 1);
    mGlRenderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    log::info("viewer " + std::to_string(width) + "x" + std::to_string(height) + " on " + mGlRenderer);

    glfwSetWindowUserPointer(mWindow, this);
    glfwSetMouseButtonCallback(mWindow, [](GLFWwindow* w, int b, int a, int) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onMouseButton(b, a);
    });
    glfwSetCursorPosCallback(mWindow, [](GLFWwindow* w, double x, double y) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onCursor(x, y);
    });
    glfwSetScrollCallback(mWindow, [](GLFWwindow* w, double, double dy) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onScroll(dy);
    });
    glfwSetKeyCallback(mWindow, [](GLFWwindow* w, int k, int, int a, int) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->onKey(k, a);
    });
    glfwSetDropCallback(mWindow, [](GLFWwindow* w, int n, const char** paths) {
        static_cast<Viewer*>(glfwGetWindowUserPointer(w))->drop(std::vector<std::string>(paths, paths + n));
    });
    // ImGui after ours: its GLFW backend calls the callbacks it finds installed.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(mWindow, true);
    ImGui_ImplOpenGL3_Init("#version 450");
    mImGui = true;

    load(desc, false, "");
    for (const std::string& s : mOptions.sets) applySetting(s);
    for (const fs::path& dir : {assetDirectory() / "hdri", assetDirectory() / "models"}) {
        std::vector<fs::path> found;
        for (const auto& e : fs::directory_iterator(dir))
            if (isImageFile(e.path()) || isModelFile(e.path())) found.push_back(fs::absolute(e.path()));
        std::sort(found.begin(), found.end());
        for (const fs::path& p : found) (isModelFile(p) ? mModelChoices : mEnvChoices).push_back(p);
    }
    for (const fs::path& p : {mDesc.environment.file, mDesc.model.file})
        if (!p.empty()) {
            auto& list = isModelFile(p) ? mModelChoices : mEnvChoices;
            if (std::find(list.begin(), list.end(), fs::absolute(p)) == list.end())
                list.push_back(fs::absolute(p));
        }

    using Clock = std::chrono::steady_clock;
    Clock::time_point last = Clock::now();
    double clock = 0.0;
    for (int frame = 0; !glfwWindowShouldClose(mWindow); ++frame) {
        glfwPollEvents();
        runScript(frame);
        // Headless runs step the scene's clock by whole frames, as `arlight render` does.
        const Clock::time_point now = Clock::now();
        const double real = std::chrono::duration<double>(now - last).count();
        last = now;
        const float dt = mOptions.frames > 0 ? 1.0f / mScene.fps : static_cast<float>(std::min(real, 0.25));
        if (frame > 0) clock += dt;
        int w = 0, h = 0;
        renderSize(w, h);
        if (w != mScene.width || h != mScene.height) {
            mScene.width = w, mScene.height = h;
            mRenderer->resize(w, h, mScene.samples);
        }
        if (mControls.spinDegPerSecond != 0.0f && frame > 0) {
            mControls.rotationDeg =
                std::fmod(mControls.rotationDeg + mControls.spinDegPerSecond * dt + 540.0f, 360.0f) - 180.0f;
            mDirty = true;
        }
        applyControls();
        // Video plates, probe sequences: the next frame (the last one stays once a source ends); a pose
        // found in the plate moves the camera.
        if (frame > 0 && mSources->changing() && !mSourcesEnded) {
            mSourcesEnded = !mSources->advance(*mRenderer, mScene, frame);
            if (mDesc.background.board.present()) mCamera = mScene.camera;
        }
        mSources->match(*mRenderer, mScene, frame, frame == 0 ? -1.0f : dt);
        if (mControls.animate)
            render::applyTime(
                *mRenderer, mScene,
                mOptions.frames > 0 ? static_cast<float>(frame) / mScene.fps : static_cast<float>(clock));
        // The fences serialise CPU and GPU: only while the pass table is open.
        mRenderer->setTiming(mControls.panel && mPassesShown);
        mRenderer->render(mCamera, frame == 0 ? -1.0f : dt);
        if (mControls.panel && mPassesShown)
            mWall = mRenderer->lastTimings(), mGpu = mRenderer->lastGpuTimings();

        // The frame, letterboxed into the window, then the panel over it.
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(mWindow, &fw, &fh);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glViewport(0, 0, fw, fh);
        glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        const float scale = std::min(static_cast<float>(fw) / static_cast<float>(w),
                                     static_cast<float>(fh) / static_cast<float>(h));
        const int dw = std::max(1, static_cast<int>(std::lround(w * scale))),
                  dh = std::max(1, static_cast<int>(std::lround(h * scale)));
        mRenderer->presentTo(0, (fw - dw) / 2, (fh - dh) / 2, dw, dh, mControls.exposureEv);
        if (mControls.panel) {
            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            drawPanel();
            ImGui::Render();
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        }
        if (mOptions.frames > 0 && frame + 1 >= mOptions.frames && !mOptions.windowShot.empty()) {
            // The whole window, panel included (bottom-up rows from GL).
            std::vector<unsigned char> rgba(static_cast<std::size_t>(fw) * fh * 4), flipped(rgba.size());
            glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
            const std::size_t row = static_cast<std::size_t>(fw) * 4;
            for (int y = 0; y < fh; ++y)
                std::copy_n(&rgba[static_cast<std::size_t>(fh - 1 - y) * row], row,
                            &flipped[static_cast<std::size_t>(y) * row]);
            io::writePngRgba8(mOptions.windowShot, fw, fh, flipped);
        }
        glfwSwapBuffers(mWindow);
        mFrameMs = 0.9 * mFrameMs + 0.1 * 1000.0 * real;
        if (mOptions.frames > 0 && frame + 1 >= mOptions.frames) {
            if (!mOptions.screenshot.empty()) screenshot(mOptions.screenshot);
            break;
        }
    }
    return 0;
}

}  // namespace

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

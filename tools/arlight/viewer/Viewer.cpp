// The viewer's window, loading and frame loop (Viewer.h).
#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>
// GLFW after epoxy (which provides the GL declarations).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "Viewer.h"
#include "arlight/capture/Video.h"
#include "arlight/core/Assets.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"
#include "arlight/io/ImageIO.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {
std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}
}  // namespace

bool isModelFile(const fs::path& p) {
    const std::string e = lower(p.extension().string());
    return e == ".obj" || e == ".gltf" || e == ".glb";
}

bool isImageFile(const fs::path& p) {
    const std::string e = lower(p.extension().string());
    return e == ".exr" || e == ".hdr" || e == ".png" || e == ".jpg" || e == ".jpeg";
}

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

render::SceneDesc Viewer::describe(const std::string& input) const {
    const fs::path demo = assetDirectory() / "scenes" / "demo.json";
    if (input.empty()) return render::readSceneFile(demo);
    const fs::path p = input;
    if (lower(p.extension().string()) == ".json") return render::readSceneFile(p);
    if (isModelFile(p)) {
        render::SceneDesc d = render::readSceneFile(demo);
        if (!fs::exists(p)) fail(p.string(), "cannot open: no such file");
        render::useModelInShippedScene(d, fs::absolute(p));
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
void Viewer::load(const render::SceneDesc& desc, bool keepControls, const std::string& what) {
    render::Scene scene;
    std::unique_ptr<sources::SceneSources> frameSources;
    render::SceneDesc d = desc;
    // The viewer draws the renderer's own composite: a distorted plate undistorted (docs/ar.md).
    d.background.camera = "undistorted";
    try {
        // The same sources and loading as `arlight render`: video plates, calibrations, poses, matches.
        frameSources = std::make_unique<sources::SceneSources>(d, 0, false);
        scene = frameSources->load(d);
    } catch (const Error& e) {
        if (!mRenderer) throw;  // nothing to keep yet
        setStatus(e.what(), true);
        return;
    }
    const bool first = !mRenderer;
    mDesc = d;
    mSources = std::move(frameSources);
    mSourcesEnded = false;
    mScene = std::move(scene);
    if (first) mRenderer = std::make_unique<render::Renderer>();
    int w = 0, h = 0;
    renderSize(w, h);
    mScene.width = w, mScene.height = h;
    render::applyScene(*mRenderer, mScene);
    if (!keepControls) {
        const bool panel = mControls.panel;
        mControls = Controls{};
        mControls.desc = d;
        mControls.panel = first ? true : panel;
        // With the chain off, the panel's post settings start with the paper's bloom.
        if (!d.post.enabled) mControls.desc.post.settings.bloom.mode = post::BloomMode::Paper;
    }
    mDirty = true;
    resetCamera();
    if (!first) setStatus("loaded " + what, false);
}

void Viewer::drop(const std::vector<std::string>& paths) {
    for (const std::string& s : paths) dropOne(s);
}

void Viewer::dropOne(const fs::path& p) {
    render::SceneDesc d = mDesc;
    const bool shift = mWindow && (glfwGetKey(mWindow, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                                   glfwGetKey(mWindow, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS);
    const auto remember = [&](std::vector<fs::path>& list, const fs::path& file) {
        if (!mStatusError && std::find(list.begin(), list.end(), file) == list.end()) list.push_back(file);
    };
    if (!fs::exists(p)) {
        setStatus(p.string() + ": cannot open: no such file", true);
    } else if (lower(p.extension().string()) == ".json") {
        try {
            d = render::readSceneFile(p);
        } catch (const Error& e) {
            setStatus(e.what(), true);
            return;
        }
        load(d, false, p.filename().string());
    } else if (isModelFile(p)) {
        render::useModelInShippedScene(d, fs::absolute(p));
        load(d, true, p.filename().string());
        remember(mModelChoices, d.model.file);
    } else if (capture::isVideoFile(p) || (isImageFile(p) && shift)) {
        // A video, or a picture dropped with Shift held: the background plate (AR).
        d.background.file = fs::absolute(p);
        d.background.intrinsics.clear();  // a calibration belongs to its own plate
        d.background.board = {};
        if (!d.has("post")) d.post.enabled = false;
        load(d, true, p.filename().string());
    } else if (isImageFile(p)) {
        d.environment.file = fs::absolute(p);
        d.environment.projection = std::nullopt;
        load(d, true, p.filename().string());
        remember(mEnvChoices, d.environment.file);
    } else {
        setStatus(p.string() +
                      ": not a scene (.json), a model (.obj, .gltf, .glb), an environment (.exr, .hdr, "
                      ".png, .jpg) or a video",
                  true);
    }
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
    io::writePngRgba8(path, mScene.width, mScene.height,
                      mRenderer->readDisplay(mControls.desc.output.exposure));
    std::printf("%s\n", fs::absolute(path).string().c_str());
    std::fflush(stdout);
}

// The whole window, panel included (bottom-up rows from GL).
void Viewer::windowShot(int fw, int fh) {
    std::vector<unsigned char> rgba(static_cast<std::size_t>(fw) * fh * 4), flipped(rgba.size());
    glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    const std::size_t row = static_cast<std::size_t>(fw) * 4;
    for (int y = 0; y < fh; ++y)
        std::copy_n(&rgba[static_cast<std::size_t>(fh - 1 - y) * row], row,
                    &flipped[static_cast<std::size_t>(y) * row]);
    io::writePngRgba8(mOptions.windowShot, fw, fh, flipped);
}

void Viewer::openWindow(int width, int height) {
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
    installCallbacks();
    // ImGui after ours: its GLFW backend calls the callbacks it finds installed.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(mWindow, true);
    ImGui_ImplOpenGL3_Init("#version 450");
    mImGui = true;
}

// The panel's pickers: the shipped probes and models, and the scene's own.
void Viewer::listChoices() {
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
}

// One frame: the sources and controls, the render, the frame letterboxed into the window, the panel.
void Viewer::drawFrame(int frame, float dt, double clock, double real) {
    int w = 0, h = 0;
    renderSize(w, h);
    if (w != mScene.width || h != mScene.height) {
        mScene.width = w, mScene.height = h;
        mRenderer->resize(w, h, mScene.samples);
    }
    float& rotation = mControls.desc.environment.rotationDegrees;
    if (mControls.spinDegPerSecond != 0.0f && frame > 0) {
        rotation = std::fmod(rotation + mControls.spinDegPerSecond * dt + 540.0f, 360.0f) - 180.0f;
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
    if (mControls.panel && mPassesShown) mWall = mRenderer->lastTimings(), mGpu = mRenderer->lastGpuTimings();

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
    mRenderer->presentTo(0, (fw - dw) / 2, (fh - dh) / 2, dw, dh, mControls.desc.output.exposure);
    if (mControls.panel) {
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        drawPanel();
        ImGui::Render();
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    }
    if (mOptions.frames > 0 && frame + 1 >= mOptions.frames && !mOptions.windowShot.empty())
        windowShot(fw, fh);
    glfwSwapBuffers(mWindow);
    mFrameMs = 0.9 * mFrameMs + 0.1 * 1000.0 * real;
}

int Viewer::run() {
    mScript = parseScript(mOptions.at);
    render::SceneDesc desc = describe(mOptions.input);
    if (!mOptions.env.empty())
        desc.environment.file = fs::absolute(mOptions.env), desc.environment.projection = std::nullopt;
    if (!mOptions.background.empty()) {
        desc.background.file = fs::absolute(mOptions.background);
        if (!desc.has("post")) desc.post.enabled = false;
    }
    if (!mOptions.intrinsics.empty()) desc.background.intrinsics = fs::absolute(mOptions.intrinsics);
    const bool demoSized = mOptions.input.empty() || isModelFile(mOptions.input);
    openWindow(mOptions.width ? mOptions.width : (demoSized ? 1280 : desc.output.width),
               mOptions.height ? mOptions.height : (demoSized ? 720 : desc.output.height));
    load(desc, false, "");
    for (const std::string& s : mOptions.sets) applySetting(s);
    listChoices();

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
        drawFrame(frame, dt, clock, real);
        if (mOptions.frames > 0 && frame + 1 >= mOptions.frames) {
            if (!mOptions.screenshot.empty()) screenshot(mOptions.screenshot);
            break;
        }
    }
    return 0;
}

}  // namespace arlight::tool

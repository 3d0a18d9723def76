#include "arlight/sources/SceneSources.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "arlight/capture/GpuPlateComposite.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"

namespace arlight::sources {

SceneSources::SceneSources(render::SceneDesc& desc, int maxFrames, bool keepFps)
    : mMatch(desc.background.matchHalfLife, desc.background.matchHalfLife) {
    const render::SceneDesc::Background& bg = desc.background;
    if (bg.board.present()) {
        mTarget = capture::parseBoardTarget(bg.board.chessboard, bg.board.square, bg.board.aruco,
                                            bg.board.markerLength, bg.board.charuco);
        if (bg.file.empty())
            throw Error("finding the pose in the plate needs a background plate (--background)");
    }
    if (bg.match == "auto" && bg.file.empty())
        throw Error("--match auto needs a background plate (--background)");
    if (!bg.intrinsics.empty() && bg.file.empty())
        fail(bg.intrinsics.string(), "intrinsics need a background plate (--background)");

    // A changing environment: its first frame replaces the environment file.
    const render::SceneDesc::Environment& env = desc.environment;
    if (!env.sequence.empty() && !env.video.empty())
        throw Error("give a probe sequence or a ball video, not both");
    if (!env.sequence.empty()) mEnvironment = capture::openProbeSequence(env.sequence);
    if (!env.video.empty()) {
        std::optional<capture::Circle> circle;
        if (env.ball != "detect") circle = capture::parseCircle(env.ball, "--ball");
        mEnvironment = capture::openBallVideo(env.video, circle);
    }
    // Every frame of a changing source unless asked for fewer; the shortest source ends the sequence.
    std::optional<int> available;
    if (mEnvironment) {
        available = std::max(1, mEnvironment->frameCount());
        mFirst.emplace();
        if (!mEnvironment->next(*mFirst)) throw Error("the environment sequence has no frame");
    }
    // The plate: a picture or a video, undistorted, with the pose found in it.
    if (!bg.file.empty()) {
        mPlates =
            std::make_unique<capture::PlateSource>(bg.file, bg.intrinsics, mTarget, bg.camera == "original");
        mPlates->next(mPlate);
        // The plate's sharpness and noise, from its first frame.
        if (bg.matchBlur) mLook.blurSigma = capture::estimateBlur(outputPlate());
        if (bg.matchNoise) mLook.noise = capture::estimateNoise(outputPlate());
        if (mPlates->isVideo()) {
            const int count = std::max(1, mPlates->framesLeft() + 1);
            available = available ? std::min(*available, count) : count;
            if (!keepFps && mPlates->fps() > 0) desc.animation.fps = static_cast<float>(mPlates->fps());
        }
    }
    if (available) desc.animation.frames = maxFrames > 0 ? std::min(maxFrames, *available) : *available;
    mDesc = desc;
}

void SceneSources::placeCamera(render::Scene& scene) const {
    if (!mPlate.pose) return;
    scene.camera.position = mPlate.pose->cameraPosition();
    scene.camera.target = mPlate.pose->lookAt();
    scene.camera.up = mPlate.pose->up();
}

render::Scene SceneSources::load(const render::SceneDesc& desc) {
    render::Scene scene =
        render::loadScene(desc, mFirst, mPlates ? std::optional<ImageRGBA>(mPlate.image) : std::nullopt);
    if (const capture::LensMap* l = lens()) {
        // A pinhole camera covering the whole distorted plate: the lens map's render.
        scene.camera.intrinsics =
            render::Intrinsics{l->fx, l->fy, l->cx, l->cy, l->renderWidth, l->renderHeight};
    } else if (mPlates && mPlates->calibration()) {
        const capture::Calibration& cal = *mPlates->calibration();
        scene.camera.intrinsics = render::Intrinsics{cal.fx, cal.fy, cal.cx, cal.cy, cal.width, cal.height};
    }
    placeCamera(scene);
    return scene;
}

bool SceneSources::advance(render::Renderer& renderer, render::Scene& scene, int k) {
    if (mEnvironment) {
        if (!mEnvironment->next(mLatest)) return false;
        mHasLatest = true;
        renderer.updateEnvironment(mLatest);
    }
    if (mPlates && mPlates->isVideo()) {
        if (!mPlates->next(mPlate)) return false;
        if (!mLayersOnly) renderer.setPlate(mPlate.image);
        if (mPlate.pose) {
            placeCamera(scene);
        } else if (mTarget) {
            log::warn(mDesc.background.file.string() + ": frame " + std::to_string(k) +
                      ": no board found, the last pose is kept");
        }
    }
    return true;
}

void SceneSources::match(render::Renderer& renderer, const render::Scene& scene, int k, float dt) {
    if (mDesc.background.match != "auto" || !mPlates) return;
    const envmap::EnvMap& probe = mHasLatest ? mLatest : scene.environment;
    // The match depends on the plate, the probe and the directions the camera sees: measured again only
    // when one of them changed (a still plate under a still camera in the viewer: once).
    const render::Camera& c = scene.camera;
    const bool same = mMeasured && mMeasuredPlate == mPlate.index && !mEnvironment &&
                      mMeasuredRotation == scene.environmentSettings.rotation &&
                      mMeasuredCamera.position == c.position && mMeasuredCamera.target == c.target &&
                      mMeasuredCamera.up == c.up;
    if (!same) {
        mLastMatch = render::matchPlate(mPlate.image, c, probe, scene.environmentSettings.rotation);
        mMeasured = true, mMeasuredPlate = mPlate.index,
        mMeasuredRotation = scene.environmentSettings.rotation, mMeasuredCamera = c;
    }
    const render::PlateMatch& m = mLastMatch;
    if (m.samples == 0 && !same)
        log::warn(mDesc.background.file.string() + ": frame " + std::to_string(k) +
                  ": no pixel to match the probe to (all clipped or black)");
    const float factor = m.samples > 0 ? mMatch.update(m.factor, dt) : mMatch.scale();
    renderer.setEnvironmentIntensity(scene.environmentSettings.intensity * factor);
    mReport = MatchReport{m, factor};
    if (mDesc.background.matchColor && m.samples > 0) mLook.gains = m.gains, mLook.saturation = m.saturation;
    if (k == 0) {
        char line[200];
        std::snprintf(line, sizeof line,
                      "the probe matched to the plate: intensity x %.4g (%d pixels, spread %.2f stops)",
                      m.factor, m.samples, m.spread);
        log::info(line);
    }
}

SceneSources::~SceneSources() = default;

const std::vector<unsigned char>& SceneSources::compositeOnGpu(const render::Renderer& renderer,
                                                               float objectScale, int frame) {
    if (!mGpuComposite) {
        mGpuComposite = std::make_unique<capture::GpuPlateComposite>();
        mGpuComposite->setLens(lens());
    }
    if (mGpuPlate != mPlate.index) {
        mGpuComposite->setPlate(outputPlate());
        mGpuPlate = mPlate.index;
    }
    const render::LayerTextures t = renderer.layerTextures();
    return mGpuComposite->composite(t.object, t.shadow, t.width, t.height, mLook, objectScale,
                                    static_cast<std::uint32_t>(frame));
}

const ImageRGBA& SceneSources::composite(const render::ArPasses& layers, float objectScale, int frame) {
    capture::compositeOverPlate(layers.object, layers.shadow, outputPlate(), lens(), mLook, objectScale,
                                static_cast<std::uint32_t>(frame), mComposite);
    return mComposite;
}

}  // namespace arlight::sources

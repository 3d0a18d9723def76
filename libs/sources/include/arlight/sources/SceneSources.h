#pragma once
// What changes from frame to frame in a scene, shared by `arlight render` and `arlight view` so that both
// draw the same frames: the environment (a probe sequence or a mirror-ball video), the background plate
// (a picture or a video, undistorted with its calibration, the camera's pose found in it), and the
// automatic intensity match of the probe to the plate.

#include <memory>
#include <optional>

#include "arlight/capture/Plate.h"
#include "arlight/capture/PlateLook.h"
#include "arlight/capture/Sequence.h"
#include "arlight/post/Adaptation.h"
#include "arlight/render/PlateMatch.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"

namespace arlight::capture {
class GpuPlateComposite;
}

namespace arlight::sources {

class SceneSources {
  public:
    /// Opens the description's sources and reads their first frames. The sequence then has the shortest
    /// source's frames (at most `maxFrames` when > 0), and a video plate's frame rate unless `keepFps`.
    /// Throws Error naming the file or key.
    SceneSources(render::SceneDesc& desc, int maxFrames, bool keepFps);
    ~SceneSources();

    /// The scene with the first frames: the plate undistorted, the camera given the plate's intrinsics
    /// and the pose found in it.
    render::Scene load(const render::SceneDesc& desc);

    /// Whether the renderer only draws the layers, which composite() or compositeOnGpu() put over the
    /// plate (the AR output without a post chain): then a video plate's frames are not uploaded to the
    /// renderer, which does not draw them. Off by default (the renderer draws the plate behind the object).
    void setLayersOnly(bool on) { mLayersOnly = on; }

    /// Moves to frame k (> 0): the next environment and plate into the renderer (unless setLayersOnly), the
    /// camera to the pose found in the plate (the last one where the board is not found). False when a source
    /// has ended.
    bool advance(render::Renderer& renderer, render::Scene& scene, int k);

    /// The automatic intensity match for the current frame when the scene asks for it (dt: seconds since
    /// the last frame, negative for the first).
    void match(render::Renderer& renderer, const render::Scene& scene, int k, float dt);

    /// The pose found in the current frame's plate; none without a board, or when this frame's plate did
    /// not show it (the camera keeps the last pose).
    const std::optional<capture::Pose>& pose() const { return mPlate.pose; }
    /// The current frame's automatic intensity match: the plate's measure and the factor applied after
    /// smoothing over frames; none when the scene does not ask for the match.
    struct MatchReport {
        render::PlateMatch measured;
        float applied = 1.0f;
    };
    const std::optional<MatchReport>& matchReport() const { return mReport; }

    /// The plate's look measured for the object (capture/PlateLook.h): its noise and blur measured in the
    /// first frame (as the scene's keys ask), its colour from the current frame's match.
    const capture::PlateLook& look() const { return mLook; }
    /// The lens map when the output keeps the plate's own, distorted, camera (background.camera original);
    /// none otherwise (the render's geometry is the output's).
    const capture::LensMap* lens() const { return mPlates && mPlates->lens() ? &*mPlates->lens() : nullptr; }
    /// The current frame's plate in the output's geometry (as read, or undistorted).
    const ImageRGBA& outputPlate() const { return mPlate.original.empty() ? mPlate.image : mPlate.original; }
    /// The AR picture of the current frame: the renderer's layers (Renderer::renderLayers) with the plate's
    /// look, over the plate, in the output's geometry (capture::compositeOverPlate); `objectScale`
    /// multiplies the object (2^exposure), `frame` seeds the noise. Valid until the next call.
    const ImageRGBA& composite(const render::ArPasses& layers, float objectScale, int frame);
    /// The same picture as 8-bit sRGB RGBA (io::encodeSrgb8's, within a code), made on the GPU from the
    /// layers `renderer` drew last (Renderer::drawLayers) without reading them back
    /// (capture::GpuPlateComposite), in the renderer's context. Valid until the next call.
    const std::vector<unsigned char>& compositeOnGpu(const render::Renderer& renderer, float objectScale,
                                                     int frame);

    /// Whether anything changes from frame to frame.
    bool changing() const { return mEnvironment != nullptr || (mPlates && mPlates->isVideo()); }

  private:
    void placeCamera(render::Scene& scene) const;
    std::optional<MatchReport> mReport;

    render::SceneDesc mDesc;
    std::unique_ptr<capture::EnvironmentSource> mEnvironment;
    std::optional<envmap::EnvMap> mFirst;
    envmap::EnvMap mLatest;
    bool mHasLatest = false;
    std::optional<capture::BoardTarget> mTarget;
    std::unique_ptr<capture::PlateSource> mPlates;
    capture::PlateFrame mPlate;
    capture::PlateLook mLook;
    ImageRGBA mComposite;
    std::unique_ptr<capture::GpuPlateComposite> mGpuComposite;
    int mGpuPlate = -1;  // the plate frame the GPU composite holds
    bool mLayersOnly = false;
    post::EyeAdaptation mMatch;
    // The last measurement, and what it was measured for.
    render::PlateMatch mLastMatch;
    bool mMeasured = false;
    int mMeasuredPlate = -1;
    float mMeasuredRotation = 0.0f;
    render::Camera mMeasuredCamera;
};

}  // namespace arlight::sources

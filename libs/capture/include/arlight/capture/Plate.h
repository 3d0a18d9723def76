#pragma once
// The background plate of an AR composite, frame by frame: a still picture (PNG, JPEG, EXR, HDR) or a
// video, with its camera. With a calibration, each frame is checked against its size and undistorted;
// with a board target, the camera's pose is found in each frame (before undistortion, with the
// calibration's distortion model).

#include <filesystem>
#include <memory>
#include <optional>

#include "arlight/capture/Calibration.h"
#include "arlight/capture/Lens.h"
#include "arlight/capture/Pose.h"
#include "arlight/core/Image.h"

namespace arlight::capture {

class VideoReader;

/// One frame of the plate.
struct PlateFrame {
    ImageRGBA image;           ///< linear RGBA, undistorted when there is a calibration (the render's view)
    ImageRGBA original;        ///< as read, when the output keeps the plate's own camera and a lens
                               ///< distorts it (image is then the lens map's render geometry); else empty
    std::optional<Pose> pose;  ///< with a target: the pose in this frame; none when it was not found
    int index = 0;
};

class PlateSource {
  public:
    /// Opens `file` (a video by its extension, see isVideoFile, else an image); reads the calibration
    /// when given. A target needs a calibration. Throws Error naming the file.
    /// `originalCamera`: with a distorted calibration, each frame is undistorted into the lens map's render
    /// geometry (Lens.h) and kept as read too (PlateFrame::original); else undistorted in place.
    PlateSource(const std::filesystem::path& file, const std::filesystem::path& intrinsics = {},
                std::optional<BoardTarget> target = std::nullopt, bool originalCamera = false);
    ~PlateSource();

    /// The next frame; false after the last (a still picture has one). Throws Error naming the file when
    /// the frame's size is not the calibration's, or when the target is not found in the first frame (in
    /// later frames of a video, frame.pose is left empty and the caller keeps the last pose).
    bool next(PlateFrame& frame);

    bool isVideo() const { return mVideo != nullptr; }
    /// Frames left as far as the source knows (a video's container count; 1 or 0 for a still).
    int framesLeft() const;
    /// The video's frame rate (0 for a still or when unknown).
    double fps() const;
    const std::optional<Calibration>& calibration() const { return mCalibration; }
    /// The lens map when frames are kept in their own distorted camera (originalCamera); else none.
    const std::optional<LensMap>& lens() const { return mLens; }
    const std::filesystem::path& file() const { return mFile; }

  private:
    std::filesystem::path mFile, mIntrinsics;
    std::optional<Calibration> mCalibration;
    std::optional<LensMap> mLens;
    std::optional<BoardTarget> mTarget;
    std::unique_ptr<VideoReader> mVideo;
    int mIndex = 0;
};

}  // namespace arlight::capture

#pragma once
// Environments that change every frame, read one frame at a time: a numbered sequence of probe images, or
// a video of a mirror ball (OpenCV's videoio), each frame unwrapped (MirrorBall.h).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "arlight/capture/MirrorBall.h"
#include "arlight/envmap/EnvMap.h"

namespace arlight::capture {

/// A source of one environment per frame.
class EnvironmentSource {
  public:
    virtual ~EnvironmentSource() = default;
    /// The next frame's environment; false after the last.
    virtual bool next(envmap::EnvMap& out) = 0;
    /// Frames in the source (as far as it knows; videos report their container's count).
    virtual int frameCount() const = 0;
};

/// The file name of frame `index` in a pattern with one printf-style integer field ("%d", "%04d");
/// throws Error unless the pattern has exactly one.
std::string sequenceFileName(const std::string& pattern, int index);

/// Probe images frame_0, frame_1, ... named by `pattern` ("probes/frame_%04d.exr"), starting at 0 (or 1
/// when there is no frame 0) and ending before the first missing number; each loaded as
/// envmap::loadEnvMap does (projection from the aspect ratio). Throws Error naming the pattern when
/// there is no first frame.
std::unique_ptr<EnvironmentSource> openProbeSequence(const std::string& pattern);

/// A video of a mirror ball: each frame decoded (8-bit sRGB, linearised), the ball cropped at `circle` (or
/// detected in the first frame) and unwrapped to a lat-long environment `width` texels wide (0: twice the
/// ball's radius). Throws Error naming the file when it cannot be opened or has no frame.
std::unique_ptr<EnvironmentSource> openBallVideo(const std::filesystem::path& video,
                                                 std::optional<Circle> circle, int width = 0);

}  // namespace arlight::capture

#pragma once
// GpuPost: the post chain of Post.h on the GPU (OpenGL 4.5): metering (compute: log-average and a
// luminance histogram, then key, white and eye adaptation into a GPU buffer, no readback), bloom (paper or
// modern), glare streaks and the tone curve (fragment passes). Each pass has its CPU reference in Post.h;
// the shaders are in libs/post/shaders. Intermediate images are RGBA16F on a GPU,
// RGBA32F on a software rasteriser. Requires a current GL 4.5 context; this header includes no GL header.

#include <memory>

#include "arlight/core/Image.h"
#include "arlight/post/Post.h"

namespace arlight::post {

class GpuPost {
  public:
    /// Compiles the programs; a GL 4.5 context must be current.
    GpuPost();
    ~GpuPost();
    GpuPost(const GpuPost&) = delete;
    GpuPost& operator=(const GpuPost&) = delete;

    /// Eye adaptation half-lives in seconds (brightening, darkening); see Adaptation.h.
    void setAdaptation(float brightenHalfLife, float darkenHalfLife);
    /// Forgets the adaptation state: the next frame uses its own metered exposure.
    void resetAdaptation();

    /// Runs the chain on a w x h texture (GL name; read with texelFetch, rows as stored) into the result
    /// texture: display-linear, in [0, 1], the intermediates' format. dt: seconds since the previous frame
    /// for adaptation (negative: no adaptation, this frame's exposure). flipY: the texture is bottom-up (a GL
    /// frame), so the glare's vertical direction is flipped to match the picture.
    void process(unsigned hdrTexture, int width, int height, const PostSettings& settings, float dt = -1.0f,
                 bool flipY = false);

    /// GL name of the result texture (the intermediates' format, the input's size).
    unsigned resultTexture() const;
    /// The result read back (rows as stored).
    ImageRGBA readResult() const;
    /// The exposure the last frame used (read back).
    Exposure readExposure() const;
    /// Turns a GPU timer query around process() on or off; lastMs() gives its time.
    void setTiming(bool on);
    double lastMs() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace arlight::post

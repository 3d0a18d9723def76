#pragma once
// FrameTargets: the frame's render targets - the multisampled HDR colour and depth the passes draw into,
// the resolved HDR frame (RGBA16F; the post chain's input, readHdr), a one-sample depth for the
// compositor's depth layer, and the 8-bit sRGB display image.

#include "arlight/core/Image.h"
#include "arlight/gpu/Gl.h"
#include "arlight/render/Camera.h"

namespace arlight::render {

class FrameTargets {
  public:
    /// (Re)allocates the targets at width x height with `samples` MSAA samples (clamped to the GPU's);
    /// throws Error on an empty or too large size. Nothing happens when nothing changed.
    void resize(int width, int height, int samples);
    bool ready() const { return mMsaaFbo.id() != 0; }
    int width() const { return mWidth; }
    int height() const { return mHeight; }
    int samples() const { return mSamples; }
    GLuint msaaFramebuffer() const { return mMsaaFbo.id(); }
    GLuint resolved() const { return mResolveTex.id(); }
    GLuint displayFramebuffer() const { return mDisplayFbo.id(); }
    GLuint display() const { return mDisplayTex.id(); }
    /// The multisampled colour resolved into resolved().
    void resolve() const;
    /// The resolved HDR frame (RGBA, row 0 at the top).
    ImageRGBA readHdr() const;
    /// The multisampled depth as distance along the camera's view axis (1e10 where nothing was drawn).
    Image<float> readDepth(const Camera& camera) const;
    /// The display image as 8-bit sRGB RGBA bytes, row 0 at the top.
    std::vector<unsigned char> readDisplay() const;

  private:
    void allocate(int width, int height, int samples);
    int mWidth = 0, mHeight = 0, mSamples = 1;
    gpu::Framebuffer mMsaaFbo, mResolveFbo, mDisplayFbo, mDepthFbo;
    gpu::Renderbuffer mDepthResolved, mMsaaColor, mMsaaDepth;
    gpu::Texture mResolveTex, mDisplayTex;
};

}  // namespace arlight::render

#pragma once
// FrameTargets: the frame's render targets - the multisampled HDR colour and depth the passes draw into,
// the resolved HDR frame (RGBA16F; the post chain's input, readHdr), a second resolved frame that keeps a
// resolve while the next frame is drawn (the object layer while the shadow layer is), a one-sample depth (the
// compositor's depth layer, and the depth the shadow layer is drawn on at one sample), the 8-bit sRGB
// display image, and at one sample the object's lights' visibility kept on screen.

#include <cstdint>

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
    /// Keeps the last resolve: it becomes kept() and the next resolve goes to the other texture (a swap,
    /// nothing is copied).
    void keepResolved();
    /// The resolve kept by keepResolved().
    GLuint kept() const { return mKeptTex.id(); }
    /// The resolved HDR frame (RGBA, row 0 at the top).
    ImageRGBA readHdr() const { return read(mResolveTex.id()); }
    /// The kept resolve (RGBA, row 0 at the top).
    ImageRGBA readKept() const { return read(mKeptTex.id()); }
    /// The multisampled depth copied to the one-sample depth (one sample of each pixel, not an average).
    void resolveDepth() const;
    /// A one-sample framebuffer: resolved() as its colour, the one-sample depth as its depth. A layer drawn
    /// into it needs no resolve.
    GLuint oneSampleFramebuffer() const { return mResolveFbo.id(); }
    /// The one-sample depth (resolveDepth) as distance along the camera's view axis (1e10 where nothing was
    /// drawn).
    Image<float> readDepth(const Camera& camera) const;
    /// The display image as 8-bit sRGB RGBA bytes, row 0 at the top.
    std::vector<unsigned char> readDisplay() const;
    /// Copies the multisampled colour (a background just drawn) into a copy of the same size and samples,
    /// allocated on first use; restoreBackground() copies it back (one blit for the full-screen pass), or
    /// returns false when there is none (none kept since the targets were allocated).
    void keepBackground();
    bool restoreBackground() const;
    /// At one sample a pixel: a framebuffer with the frame's colour and depth and, as its colour attachment
    /// 1, an RGBA8 texture (visibility()) where the object's draw keeps its lights' visibility. Allocated on
    /// first use; throws Error with MSAA.
    GLuint visibilityFramebuffer();
    GLuint visibility() const { return mVisibilityTex.id(); }
    /// Counts the allocations: what the targets held is gone once it changes.
    std::uint64_t generation() const { return mGeneration; }

  private:
    void allocate(int width, int height, int samples);
    ImageRGBA read(GLuint texture) const;
    int mWidth = 0, mHeight = 0, mSamples = 1;
    std::uint64_t mGeneration = 0;
    gpu::Framebuffer mMsaaFbo, mResolveFbo, mKeptFbo, mDisplayFbo, mDepthFbo, mBackgroundFbo, mVisibilityFbo;
    gpu::Renderbuffer mDepthResolved, mMsaaColor, mMsaaDepth, mBackground;
    gpu::Texture mResolveTex, mKeptTex, mDisplayTex, mVisibilityTex;
};

}  // namespace arlight::render

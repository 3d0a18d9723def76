#pragma once
// Plate: the background photograph (AR) on the GPU, drawn texel for pixel behind the object; a plate of
// the same size as the last one reuses its texture (video frames).

#include "arlight/core/Image.h"
#include "arlight/gpu/Gl.h"

namespace arlight::render {

class Plate {
  public:
    /// Uploads a plate (linear RGBA, row 0 at the top); throws Error when it is empty.
    void set(const ImageRGBA& plate);
    /// No plate: the environment is the background.
    void clear();
    bool present() const { return mTexture.id() != 0; }
    GLuint texture() const { return mTexture.id(); }
    int width() const { return mWidth; }
    int height() const { return mHeight; }

  private:
    gpu::Texture mTexture;
    int mWidth = 0, mHeight = 0;
};

}  // namespace arlight::render

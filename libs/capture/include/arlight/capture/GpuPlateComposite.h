#pragma once
// The AR picture over the plate on the GPU, for 8-bit output (a PNG, a video): compositeOverPlate
// (PlateLook.h, its CPU reference) on the renderer's layers where they are drawn, so that only the final
// 8-bit picture is read back. docs/ar.md#the-plates-look.

#include <cstdint>
#include <memory>
#include <vector>

#include "arlight/capture/Lens.h"
#include "arlight/capture/PlateLook.h"
#include "arlight/core/Image.h"

namespace arlight::capture {

class GpuPlateComposite {
  public:
    /// Needs a current OpenGL 4.5 context (the renderer's: the layers are its textures).
    GpuPlateComposite();
    ~GpuPlateComposite();
    GpuPlateComposite(const GpuPlateComposite&) = delete;
    GpuPlateComposite& operator=(const GpuPlateComposite&) = delete;

    /// The plate in the output's geometry (linear RGBA, row 0 at the top); a plate of the last one's
    /// size reuses its texture (video frames).
    void setPlate(const ImageRGBA& plate);
    /// The lens map when the output is the plate's own, distorted, camera; none (nullptr) when the
    /// render's geometry is the plate's.
    void setLens(const LensMap* lens);

    /// The picture compositeOverPlate(object, shadow, plate, lens, look, objectScale, seed) makes, as
    /// io::encodeSrgb8 encodes it (within one code: the GPU's float arithmetic; the plate's own pixels
    /// exactly): 8-bit sRGB RGBA, row 0 at the top, of the plate's size. `objectTexture` and
    /// `shadowTexture` are the layers (render::LayerTextures: GL texture names, row 0 at the bottom) of
    /// the lens map's render size, or of the plate's without one. Valid until the next call.
    const std::vector<unsigned char>& composite(unsigned objectTexture, unsigned shadowTexture,
                                                int renderWidth, int renderHeight, const PlateLook& look,
                                                float objectScale, std::uint32_t seed);

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace arlight::capture

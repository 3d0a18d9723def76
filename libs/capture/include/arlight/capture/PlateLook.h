#pragma once
// The plate's look, measured in the plate and given to the rendered object only, so that the object does not
// look pasted on: the camera's colour (white balance and saturation, measured against the probe by
// render::matchPlate), its sharpness (the blur of the plate's edges) and its sensor noise (by brightness,
// per channel). Then the composite of the object and its shadow over the plate, in the plate's own camera
// when there is a lens map (Lens.h). docs/ar.md#the-plates-look.

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "arlight/capture/Lens.h"
#include "arlight/core/Image.h"

namespace arlight::capture {

/// A plate's sensor noise: the standard deviation of each channel, in sRGB-encoded units (0..1), at
/// kBins brightness levels (the encoded luminance of the pixel's neighbourhood, bin b covering
/// [b, b + 1) / kBins).
struct NoiseModel {
    static constexpr int kBins = 8;
    std::array<glm::vec3, kBins> sigma{};
    /// The noise at encoded luminance `level` (linear between the bins' centres).
    glm::vec3 at(float level) const;
    /// The largest sigma of any bin and channel.
    float peak() const;
};

/// Estimates the noise of a plate (linear RGBA, as read): on the encoded values, each pixel's response to
/// Immerkaer's (1996) noise mask (a second difference that cancels planes and quadrics), the median of its
/// magnitude per brightness bin and channel (robust to the edges and texture that leak through), over
/// pixels away from strong edges. Bins with too few pixels take their nearest neighbour's value.
NoiseModel estimateNoise(const ImageRGBA& plate);

/// Estimates the plate's blur as a Gaussian's sigma in pixels, from its edges (Zhuo and Sim 2011): at the
/// pixels of strong edges (Canny, on the linear luminance), the ratio of the gradient to the gradient once
/// blurred again by a known Gaussian gives the edge's own blur, inverted for the sampled central difference;
/// the median over the edges. 0 when the plate has too few edges (under 200 pixels) to say.
float estimateBlur(const ImageRGBA& plate);

/// What is applied to the object.
struct PlateLook {
    /// The camera's colour: a linear map of the render's colour, normalised to keep luminance (render::
    /// PlateMatch::colorTransform's form), applied to the object; its saturation also to the shadow ratio.
    glm::vec3 gains{1.0f};
    float saturation = 1.0f;
    float blurSigma = 0.0f;  ///< the plate's blur; the object gets what its own anti-aliasing lacks of it
    NoiseModel noise;        ///< added to the object's pixels, scaled by its coverage
};

/// The blur a render still needs to look like a plate of blur `plateSigma`: the render's own pixel filter
/// (4x MSAA's box, sigma 1/sqrt(12)) taken out in quadrature.
float blurToApply(float plateSigma);

/// The Gaussian of `sigma` pixels the object's blur uses, on the CPU and the GPU alike: the normalised
/// weights of offsets 0..radius (symmetric), with OpenCV's radius for float images (round(8 sigma + 1) / 2),
/// at most kMaxBlurRadius. Empty below 0.05 px (no blur).
inline constexpr int kMaxBlurRadius = 64;
std::vector<float> blurKernel(float sigma);

/// The final picture, linear RGBA in the plate's geometry:
///   object' = C(blur(object)), ratio' = desaturated(blur(shadow)), out = object' + (1 - a') ratio' plate,
/// then the noise added on the encoded values where a' > 0. `object` (premultiplied) and `shadow` are the
/// renderer's layers (render::ArPasses), warped through `lens` when given (its render size), else of the
/// plate's size. Where the object's coverage is 0 and the shadow ratio 1, the plate's pixels are kept as
/// they are (bit for bit). `objectScale` multiplies the object (the output's exposure); `seed` picks the
/// noise (the frame's index: noise that changes every frame, reproducibly).
ImageRGBA compositeOverPlate(const ImageRGBA& object, const ImageRGBA& shadow, const ImageRGBA& plate,
                             const LensMap* lens, const PlateLook& look, float objectScale,
                             std::uint32_t seed);
/// The same into `out`, whose memory is reused when it has the plate's size (a video's frames).
void compositeOverPlate(const ImageRGBA& object, const ImageRGBA& shadow, const ImageRGBA& plate,
                        const LensMap* lens, const PlateLook& look, float objectScale, std::uint32_t seed,
                        ImageRGBA& out);

}  // namespace arlight::capture

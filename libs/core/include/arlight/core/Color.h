#pragma once
// Colour helpers: the sRGB transfer function (IEC 61966-2-1) and Rec.709 luminance.

#include <cstdint>
#include <glm/vec3.hpp>

namespace arlight {

/// sRGB-encoded value in [0, 1] to linear.
float srgbToLinear(float encoded);
/// Linear value to sRGB-encoded, clamped to [0, 1].
float linearToSrgb(float linear);
/// 8-bit sRGB code to linear, through a table (exact for all 256 codes).
float srgb8ToLinear(std::uint8_t code);
/// Linear value to the nearest 8-bit sRGB code (clamped).
std::uint8_t linearToSrgb8(float linear);
/// Rec.709 / sRGB-primaries luminance of a linear colour.
inline float luminance(const glm::vec3& c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

}  // namespace arlight

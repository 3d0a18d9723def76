#pragma once
// Image files: OpenEXR (scanline and tiled, half/float/uint, any data window, every compression the
// OpenEXR library knows, DWAA/DWAB included), Radiance .hdr (RGBE), PNG and JPEG.
//
// Conventions: every image in memory is linear Rec.709 RGBA float, row 0 at the top.
// - 8-bit and 16-bit PNG/JPEG are sRGB-decoded on load (alpha stays linear).
// - EXR: the result covers the display window; texels outside the data window are 0.
// - NaN, infinite, negative and absurd (above MAX_TEXEL = 1e20) texels are set to 0 and counted in one
//   warning naming the file: the sums over an image (SH projection, metering) must not overflow a float.
// - The format is recognised from the file's content; a content that disagrees with the extension
//   (a PNG renamed .exr) is an error, as are unreadable, truncated and empty files.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "arlight/core/Image.h"

namespace arlight::io {

/// What a reader found beyond the pixels.
struct ImageInfo {
    std::size_t clampedTexels = 0;  ///< texels that held NaN, Inf or negative values, set to 0
    bool hadAlpha = false;          ///< the file had an alpha channel
};

/// Reads an image file into linear RGBA; throws Error("<path>: <problem>") on bad input.
ImageRGBA readImage(const std::filesystem::path& path, ImageInfo* info = nullptr);

/// EXR pixel type on write.
enum class ExrPixelType { Half, Float };

/// Writes an image, chosen by extension: .png (sRGB 8-bit, clamped, with alpha), .exr (linear,
/// ZIP-compressed), .hdr (RGBE). The file appears complete or not at all; throws Error on failure.
void writeImage(const std::filesystem::path& path, const ImageRGBA& image,
                ExrPixelType exrType = ExrPixelType::Half);

/// One layer of a multi-layer EXR: channels "<name>.<channel>" (just "<channel>" for an unnamed layer,
/// the one readers show), taken from the image's components in order (R, G, B, A; a lone "Z" from R).
struct ExrLayer {
    std::string name;
    const ImageRGBA* image = nullptr;
    std::vector<std::string> channels{"R", "G", "B", "A"};
    ExrPixelType type = ExrPixelType::Half;
};

/// Writes layers of the same size into one single-part EXR (ZIP), atomically; throws Error naming the
/// file when sizes differ or a channel repeats.
void writeExrLayers(const std::filesystem::path& path, std::span<const ExrLayer> layers);

/// Writes already-encoded 8-bit sRGB RGBA bytes (row 0 at the top) as a PNG, atomically.
void writePngRgba8(const std::filesystem::path& path, int width, int height,
                   const std::vector<unsigned char>& rgba);

/// The most pixels an image may have: ARLIGHT_MAX_PIXELS, or 16384 x 16384. An image beyond it, or one whose
/// header claims more pixels than its file can hold, is refused before anything is allocated
/// (docs/limits.md).
std::int64_t pixelBudget();

/// The checks readImage makes before decoding a PNG, JPEG or Radiance HDR (the budget, what the bytes can
/// hold, run-length data), for image bytes another decoder will read (a glTF's images); throws Error
/// naming `name`.
void checkImageBytes(const std::string& name, const std::vector<unsigned char>& bytes);

/// The largest texel value an image may hold: 10^20, far above any sun (~10^9 in a float EXR), low enough
/// that the sum over 10^18 of them stays finite in a float.
constexpr float MAX_TEXEL = 1e20f;

/// Clamps NaN/Inf/negative/above-MAX_TEXEL values to 0 in place and returns how many texels had one.
std::size_t sanitizeTexels(ImageRGBA& image);

/// Encodes linear RGBA to 8-bit sRGB RGBA bytes (alpha linear), clamped to [0, 1].
std::vector<unsigned char> encodeSrgb8(const ImageRGBA& image);

}  // namespace arlight::io

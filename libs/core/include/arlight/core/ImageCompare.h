#pragma once
// Image comparison for golden-image tests and `arlight diff`: peak signal-to-noise ratio of the
// display-encoded pictures (sRGB, clamped to [0, 1], alpha as stored), the largest and mean absolute
// difference, and a difference picture to look at.

#include <limits>

#include "arlight/core/Image.h"

namespace arlight {

/// How far two pictures of the same size are apart, in display-encoded units (0 .. 1).
struct ImageDifference {
    double psnr = std::numeric_limits<double>::infinity();  ///< dB, 10 log10(1 / MSE); infinite when equal
    double maxAbs = 0.0;                                    ///< the largest channel difference
    double meanAbs = 0.0;                                   ///< mean channel difference over RGBA
    int differingPixels = 0;                                ///< pixels with any channel apart by > 1/255
    ImageRGBA picture;  ///< per pixel min(1, 10 |a - b|) per channel (RGB), opaque: where they differ
};

/// Compares two linear RGBA images channel by channel after sRGB encoding (RGB) and clamping; throws
/// Error when their sizes differ or either is empty.
ImageDifference compareImages(const ImageRGBA& a, const ImageRGBA& b);

}  // namespace arlight

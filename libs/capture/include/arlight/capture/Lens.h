#pragma once
// Rendering into a plate's own, distorted, camera. A pinhole render cannot draw lens distortion, so the
// object is rendered with a pinhole camera that covers the whole plate once undistorted (the plate's camera
// matrix with its principal point moved by a margin, the frame grown by it: barrel distortion pushes the
// plate's corners outwards), and then warped, pixel by pixel, into the plate's geometry: each plate pixel
// reads the render where its ray lands (OpenCV's distortion model inverted, every coefficient the
// calibration holds). What the render does not touch keeps the plate's own pixels (docs/ar.md).

#include <glm/vec2.hpp>
#include <vector>

#include "arlight/capture/Calibration.h"
#include "arlight/core/Image.h"

namespace arlight::capture {

/// The map from a distorted plate to its pinhole render.
struct LensMap {
    int width = 0, height = 0;  ///< the plate's size (the output)
    /// The pinhole render that covers the plate: its intrinsics (OpenCV's convention) and size.
    double fx = 0, fy = 0, cx = 0, cy = 0;
    int renderWidth = 0, renderHeight = 0;
    /// Per plate pixel (row-major, row 0 at the top): where its ray lands in the render, in render pixels
    /// ((0, 0) the centre of the top-left pixel); NaN where the distortion model has no inverse.
    std::vector<glm::vec2> source;
    /// The other way, per render pixel: where its ray meets the plate, in plate pixels (undistortPlate).
    std::vector<glm::vec2> plateSource;
};

/// Built once per calibration: every pixel undistorted (cv::undistortPoints iterated to 1e-9), the margin
/// the bounding box of the plate's border asks for (at most half the plate's size on each side, where a
/// distortion model folds back on itself). Throws Error for a calibration of no size.
LensMap lensMap(const Calibration& calibration);

/// The plate undistorted into the lens map's render geometry (bilinear; black outside the plate): the
/// picture a pinhole camera with the render's intrinsics would have taken. Throws Error on a size mismatch.
ImageRGBA undistortPlate(const ImageRGBA& plate, const Calibration& calibration, const LensMap& lens);

/// An image of the render (render size) warped into the plate's geometry (plate size), bilinear; `outside`
/// where the ray leaves the render. Interpolation between equal neighbours is exact (a ratio of 1 stays 1).
ImageRGBA redistort(const ImageRGBA& render, const LensMap& lens, const glm::vec4& outside);
/// The bilinear sample of `img` at `s` (pixel coordinates, (0, 0) the centre of the top-left pixel), clamped
/// to the image; exact where the neighbours are equal.
glm::vec4 sampleBilinear(const ImageRGBA& img, glm::vec2 s);

/// The same for a depth image, nearest sample (depths do not blend across an edge).
Image<float> redistortNearest(const Image<float>& render, const LensMap& lens, float outside);

}  // namespace arlight::capture

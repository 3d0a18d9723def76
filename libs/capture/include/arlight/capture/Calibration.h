#pragma once
// Camera calibrations in OpenCV's YAML/XML format (as cv::FileStorage and OpenCV's calibration sample write
// them; read with yaml-cpp and tinyxml2, not OpenCV's unhardened parser): camera_matrix (3 x 3),
// distortion_coefficients (1 x N or N x 1, N = 4, 5, 8, 12 or 14), image_width, image_height. A plate with
// lens distortion is undistorted with the same camera matrix, so that a pinhole render with these intrinsics
// lines up with it.

#include <filesystem>
#include <vector>

#include "arlight/core/Image.h"

namespace arlight::capture {

/// A calibrated camera.
struct Calibration {
    double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pixels; (0, 0) is the centre of the top-left pixel
    int width = 0, height = 0;              ///< the image size the calibration is for
    std::vector<double> distortion;         ///< OpenCV's coefficients (k1, k2, p1, p2, k3, ...), may be empty
    /// True when some distortion coefficient is non-zero.
    bool distorted() const;
};

/// Reads a calibration; throws Error naming the file and what is missing or malformed.
Calibration readCalibration(const std::filesystem::path& path);

/// Writes a calibration in the same format (for tests and tools), atomically.
void writeCalibration(const std::filesystem::path& path, const Calibration& calibration);

/// The plate without its lens distortion (cv::undistort, the same camera matrix; bilinear); throws Error
/// when the plate's size is not the calibration's.
ImageRGBA undistortPlate(const ImageRGBA& plate, const Calibration& calibration);

}  // namespace arlight::capture

#pragma once
// Mirror-ball light probes: the ball cropped from a photograph (its circle given or detected), unwrapped
// into an environment with a per-direction confidence, and two or more balls shot from cameras turned
// about the vertical merged into one environment without the camera (the HDRShop workflow).
//
// A ball photographed by a distant camera on +Z (envmap's mirror-ball convention, docs/conventions.md):
// the point at normalised radius rho reflects the direction at angle theta from +Z with rho = sin(theta/2).
// Every image area holds the same solid angle (dOmega = 4 dA in unit-disc coordinates), but radially a
// pixel spans d theta = 2 d rho / cos(theta/2): the rim (theta -> 180 degrees, straight behind the ball)
// is smeared, and the centre (theta = 0) shows the camera and the photographer. The confidence of a
// direction is therefore cos(theta/2) = sqrt(1 - rho^2) (the radial resolution), 0 inside a cap of
// `cameraCap` around +Z (the camera's reflection) and past `rimLimit` from it.

#include <string>
#include <vector>

#include "arlight/core/Image.h"
#include "arlight/envmap/EnvMap.h"

namespace arlight::capture {

/// A circle in image pixels: x right, y down, the top-left pixel's centre at (0.5, 0.5).
struct Circle {
    double cx = 0.0, cy = 0.0, radius = 0.0;
};

/// Parses "CX,CY,R" (pixels); throws Error starting with `what` otherwise.
Circle parseCircle(const std::string& text, const std::string& what = "circle");

/// Finds the ball: the strongest circle of the Hough transform (cv::HoughCircles, gradient method) on the
/// blurred luminance, radius between a sixth of and the whole shorter side, then refined to the sub-pixel
/// centre and radius that maximise the mean gradient across it. Throws Error when none is found, ending with
/// `howToGive`: how the caller's user gives the outline instead ("give it with --circle CX,CY,R").
Circle detectBall(const ImageRGB& photo, const std::string& howToGive = "give its outline CX,CY,R by hand");

/// The ball as a mirror-ball environment of side `side` (0: twice the radius, rounded up), bilinearly
/// resampled so that the circle fills the square's inscribed disc. Throws Error when the circle leaves
/// the photograph or is smaller than 4 pixels.
envmap::EnvMap cropBall(const ImageRGB& photo, const Circle& circle, int side = 0);

/// How a ball's directions are trusted.
struct BallWeights {
    double cameraCap = 15.0 * 3.14159265358979323846 / 180.0;  ///< radians around +Z: the camera's reflection
    double rimLimit =
        170.0 * 3.14159265358979323846 / 180.0;  ///< radians from +Z past which the rim is unusable
};

/// Confidence of direction d (unit, the ball's camera frame) in [0, 1] (header comment).
float ballWeight(const glm::vec3& d, const BallWeights& w = {});

/// One ball and where its camera stood: turned by `yaw` radians about +Y from +Z toward +X around the
/// ball (Camera::orbit's convention), so that its centre shows the world direction (sin yaw, 0, cos yaw).
struct BallView {
    envmap::EnvMap ball;  ///< mirror-ball projection (cropBall)
    float yaw = 0.0f;
};

/// The environment and its confidence.
struct Unwrapped {
    envmap::EnvMap env;   ///< lat-long, world axes
    Image<float> weight;  ///< same size: the summed confidence (0: no ball saw the direction well)
};

/// Lat-long environment (`width` x width / 2) from one or more balls: each texel the confidence-weighted
/// mean of the balls that see it, so that one ball's rim and camera are filled from another. Where no
/// ball has confidence, the best of them is used as it is (weight 0 marks those texels).
Unwrapped unwrapBalls(const std::vector<BallView>& views, int width, const BallWeights& w = {});

}  // namespace arlight::capture

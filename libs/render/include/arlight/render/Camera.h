#pragma once
// Perspective camera: right-handed, looks down -Z in its own space, +Y up; OpenGL clip conventions.

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <optional>

namespace arlight::render {

/// A pinhole camera's intrinsics in OpenCV's convention: pixel (u, v) = (fx X / Z + cx, fy Y / Z + cy) for
/// a point (X, Y, Z) in the camera frame (x right, y down, z forward), (0, 0) the centre of the top-left
/// pixel, for an image of width x height pixels.
struct Intrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    int width = 0, height = 0;
};

struct Camera {
    glm::vec3 position{0.0f, 0.0f, 3.0f};  ///< metres, world
    glm::vec3 target{0.0f};                ///< look-at point, world
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovY = 0.6981317f;  ///< vertical field of view, radians (40 degrees)
    float nearPlane = 0.01f, farPlane = 1000.0f;
    std::optional<Intrinsics> intrinsics;  ///< when set, projection() reproduces them (fovY is unused)

    /// World -> camera matrix.
    glm::mat4 view() const;
    /// Camera -> clip matrix for an aspect ratio width / height; with intrinsics, their exact projection
    /// (principal point and aspect included; `aspect` unused).
    glm::mat4 projection(float aspect) const;
    /// A camera on a sphere around `target`: yaw about +Y from +Z, pitch up from the horizon (radians).
    static Camera orbit(const glm::vec3& target, float yaw, float pitch, float distance, float fovY);
};

}  // namespace arlight::render

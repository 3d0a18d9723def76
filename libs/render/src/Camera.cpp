#include "arlight/render/Camera.h"

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace arlight::render {

glm::mat4 Camera::view() const {
    return glm::lookAt(position, target, up);
}

glm::mat4 Camera::projection(float aspect) const {
    if (!intrinsics) return glm::perspective(fovY, aspect, nearPlane, farPlane);
    // OpenCV's (x right, y down, z forward) is GL's (x, -y, -z); pixel centres sit at +0.5 in GL windows.
    const Intrinsics& k = *intrinsics;
    const double w = k.width, h = k.height, n = nearPlane, f = farPlane;
    glm::dmat4 p(0.0);
    p[0][0] = 2.0 * k.fx / w;
    p[2][0] = 1.0 - 2.0 * (k.cx + 0.5) / w;
    p[1][1] = 2.0 * k.fy / h;
    p[2][1] = 2.0 * (k.cy + 0.5) / h - 1.0;
    p[2][2] = -(f + n) / (f - n);
    p[3][2] = -2.0 * f * n / (f - n);
    p[2][3] = -1.0;
    return glm::mat4(p);
}

Camera Camera::orbit(const glm::vec3& target, float yaw, float pitch, float distance, float fovY) {
    Camera c;
    c.target = target;
    c.fovY = fovY;
    c.position = target + distance * glm::vec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                               std::cos(pitch) * std::cos(yaw));
    c.nearPlane = std::max(1e-3f, distance * 0.01f);
    c.farPlane = distance * 100.0f;
    return c;
}

}  // namespace arlight::render

#include "arlight/ao/ShadowTerm.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace arlight::ao {

float triangleFormFactor(glm::vec3 p, glm::vec3 n, glm::vec3 a, glm::vec3 b, glm::vec3 c) {
    // Only a triangle seen from behind casts shadow, as in discShadow.
    const glm::vec3 faceNormal = glm::cross(b - a, c - a);
    if (!(glm::dot(faceNormal, p - a) < 0.0f)) return 0.0f;

    // Clip the triangle (relative to p) to the half-space n . q >= 0 (Sutherland-Hodgman, one plane).
    const glm::vec3 in[3] = {a - p, b - p, c - p};
    glm::vec3 poly[4];
    int count = 0;
    for (int k = 0; k < 3; ++k) {
        const glm::vec3 q0 = in[k], q1 = in[(k + 1) % 3];
        const float h0 = glm::dot(n, q0), h1 = glm::dot(n, q1);
        if (h0 >= 0.0f) poly[count++] = q0;
        if ((h0 >= 0.0f) != (h1 >= 0.0f)) poly[count++] = q0 + (h0 / (h0 - h1)) * (q1 - q0);
    }
    if (count < 3) return 0.0f;

    // Lambert's formula: F = 1/(2 pi) sum_k angle(u_k, u_k+1) * n . normalize(u_k x u_k+1).
    double sum = 0.0;
    for (int k = 0; k < count; ++k) {
        const glm::vec3 u0 = glm::normalize(poly[k]), u1 = glm::normalize(poly[(k + 1) % count]);
        const glm::vec3 cr = glm::cross(u0, u1);
        const float len = glm::length(cr);
        if (!(len > 0.0f)) continue;
        const float angle = std::atan2(len, glm::dot(u0, u1));
        sum += static_cast<double>(angle) * glm::dot(n, cr) / len;
    }
    const float f = static_cast<float>(std::abs(sum) / (2.0 * 3.14159265358979323846));
    return std::isfinite(f) ? std::min(f, 1.0f) : 0.0f;
}

}  // namespace arlight::ao

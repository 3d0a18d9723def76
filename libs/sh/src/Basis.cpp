#include "arlight/sh/Basis.h"

#include <cmath>
#include <glm/geometric.hpp>

#include "arlight/core/Math.h"

namespace arlight::sh {

std::array<double, 9> basisD(double x, double y, double z) {
    return {0.282095,
            0.488603 * y,
            0.488603 * z,
            0.488603 * x,
            1.092548 * x * y,
            1.092548 * y * z,
            0.315392 * (3.0 * z * z - 1.0),
            1.092548 * x * z,
            0.546274 * (x * x - y * y)};
}

std::array<float, 9> basis(const glm::vec3& d) {
    const auto b = basisD(d.x, d.y, d.z);
    std::array<float, 9> out;
    for (int i = 0; i < 9; ++i)
        out[static_cast<std::size_t>(i)] = static_cast<float>(b[static_cast<std::size_t>(i)]);
    return out;
}

glm::vec3 evaluate(const ShCoeffs& c, const glm::vec3& d) {
    const auto b = basis(d);
    glm::vec3 sum(0.0f);
    for (std::size_t i = 0; i < 9; ++i) sum += c[i] * b[i];
    return sum;
}

ShCoeffs rotateY(const ShCoeffs& c, float radians) {
    // Project the rotated function exactly: f'(d) = f(R^-1 d). Band-limited, so a small exact quadrature
    // (Gauss in cos theta, uniform in phi, enough for degree-4 products) recovers it.
    ShCoeffs out{};
    const int nt = 6, np = 12;
    static const double gx[6] = {-0.9324695142031521, -0.6612093864662645, -0.2386191860831969,
                                 0.2386191860831969,  0.6612093864662645,  0.9324695142031521};
    static const double gw[6] = {0.1713244923791704, 0.3607615730481386, 0.4679139345726910,
                                 0.4679139345726910, 0.3607615730481386, 0.1713244923791704};
    for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
            const double ct = gx[i], st = std::sqrt(1.0 - ct * ct), phi = TWO_PI * (j + 0.5) / np;
            const glm::vec3 d(static_cast<float>(st * std::cos(phi)), static_cast<float>(ct),
                              static_cast<float>(st * std::sin(phi)));
            const glm::vec3 f = evaluate(c, arlight::rotateY(d, -radians));
            const auto b = basisD(d.x, d.y, d.z);
            const double w = gw[i] * TWO_PI / np;
            for (std::size_t k = 0; k < 9; ++k) out[k] += f * static_cast<float>(b[k] * w);
        }
    return out;
}

}  // namespace arlight::sh

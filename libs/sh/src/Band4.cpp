#include "arlight/sh/Band4.h"

#include <cmath>
#include <glm/common.hpp>

#include "TexelSum.h"

namespace arlight::sh {

std::array<double, 9> band4Basis(double x, double y, double z) {
    constexpr double kPi = 3.14159265358979323846;
    static const double k35 = 0.75 * std::sqrt(35.0 / kPi), k35h = 0.75 * std::sqrt(35.0 / (2.0 * kPi)),
                        k5 = 0.75 * std::sqrt(5.0 / kPi), k5h = 0.75 * std::sqrt(5.0 / (2.0 * kPi)),
                        k0 = 3.0 / 16.0 * std::sqrt(1.0 / kPi), k2 = 3.0 / 8.0 * std::sqrt(5.0 / kPi),
                        k4 = 3.0 / 16.0 * std::sqrt(35.0 / kPi);
    const double x2 = x * x, y2 = y * y, z2 = z * z;
    return {k35 * x * y * (x2 - y2),
            k35h * (3.0 * x2 - y2) * y * z,
            k5 * x * y * (7.0 * z2 - 1.0),
            k5h * y * z * (7.0 * z2 - 3.0),
            k0 * (35.0 * z2 * z2 - 30.0 * z2 + 3.0),
            k5h * x * z * (7.0 * z2 - 3.0),
            k2 * (x2 - y2) * (7.0 * z2 - 1.0),
            k35h * (x2 - 3.0 * y2) * x * z,
            k4 * (x2 * (x2 - 3.0 * y2) - y2 * (3.0 * x2 - y2))};
}

Band4 projectBand4(const envmap::EnvMap& env, const std::optional<glm::vec3>& below) {
    return {detail::projectTexels(env, band4Basis, below)};
}

Band4 convolveCosine(const Band4& radiance) {
    Band4 out;
    for (std::size_t k = 0; k < 9; ++k) out.c[k] = radiance.c[k] * static_cast<float>(kCosineBand4);
    return out;
}

glm::vec3 evaluate(const Band4& coeffs, const glm::vec3& d) {
    const auto b = band4Basis(d.x, d.y, d.z);
    glm::vec3 out(0.0f);
    for (std::size_t k = 0; k < 9; ++k) out += coeffs.c[k] * static_cast<float>(b[k]);
    return out;
}

glm::vec3 Irradiance::at(const glm::vec3& n) const {
    return glm::max(sh::evaluate(bands02, n) + sh::evaluate(band4, n), glm::vec3(0.0f));
}

}  // namespace arlight::sh

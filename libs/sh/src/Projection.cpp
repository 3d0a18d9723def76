#include "arlight/sh/Projection.h"

#include <cmath>
#include <vector>

#include "TexelSum.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"
#include "arlight/core/Parallel.h"

namespace arlight::sh {

glm::vec3 uniformSampleDirection(int i, int n) {
    const double x = ((i / n) + 0.5) / n, y = ((i % n) + 0.5) / n;
    const double theta = 2.0 * std::acos(std::sqrt(1.0 - x)), phi = TWO_PI * y;
    return {static_cast<float>(std::sin(theta) * std::cos(phi)), static_cast<float>(std::cos(theta)),
            static_cast<float>(std::sin(theta) * std::sin(phi))};
}

ShCoeffs projectUniform(const envmap::EnvMap& env, int n) {
    if (n < 1) throw Error("SH projection: the sample count per side must be at least 1");
    std::array<glm::dvec3, 9> sum{};
    for (int i = 0; i < n * n; ++i) {
        const glm::vec3 d = uniformSampleDirection(i, n);
        const glm::dvec3 L = env.sample(d);
        const auto b = basisD(d.x, d.y, d.z);
        for (std::size_t k = 0; k < 9; ++k) sum[k] += L * b[k];
    }
    ShCoeffs out;
    const double w = FOUR_PI / (static_cast<double>(n) * n);
    for (std::size_t k = 0; k < 9; ++k) out[k] = glm::vec3(sum[k] * w);
    return out;
}

ShCoeffs projectExact(const envmap::EnvMap& env) {
    return detail::projectTexels(env, basisD);
}

}  // namespace arlight::sh
